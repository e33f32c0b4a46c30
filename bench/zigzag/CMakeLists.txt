add_executable(bench_zigzag bench_zigzag.cpp)
target_link_libraries(bench_zigzag PRIVATE hullopt::zigzag hullopt_warnings)
