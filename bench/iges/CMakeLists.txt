# IGES import timing on the shared hulls, and kernel evaluation speed against OCCT in one run.
add_executable(bench_iges_read bench_iges_read.cpp)
target_link_libraries(bench_iges_read PRIVATE hullopt::iges hullopt_warnings)
target_compile_definitions(bench_iges_read PRIVATE HULLOPT_SHARED_DIR="${HULLOPT_SHARED_DIR}")

add_executable(bench_nurbs_eval bench_nurbs_eval.cpp)
target_include_directories(bench_nurbs_eval PRIVATE ${PROJECT_SOURCE_DIR}/tests/iges)
target_link_libraries(bench_nurbs_eval PRIVATE hullopt::nurbs hullopt_occt hullopt_warnings)
