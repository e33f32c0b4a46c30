# Hull-form modification speed: modify (blend then shift) and the hydrostatics of the result.
add_executable(bench_modify bench_modify.cpp)
target_link_libraries(bench_modify PRIVATE hullopt::nurbs hullopt::iges hullopt_warnings)
target_compile_definitions(bench_modify PRIVATE HULLOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
