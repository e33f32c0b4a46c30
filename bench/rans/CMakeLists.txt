# RANS benchmarks (docs/benchmarks.md): Wigley double body wall time, iterations, C_T, 1 + k.
add_executable(bench_rans_wigley bench_wigley.cpp)
target_link_libraries(bench_rans_wigley PRIVATE hullopt::rans hullopt_warnings)
