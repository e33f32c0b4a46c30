# RANS benchmarks (docs/benchmarks.md): Wigley double body wall time, iterations, C_T, 1 + k.
add_executable(bench_rans_wigley bench_wigley.cpp)
target_link_libraries(bench_rans_wigley PRIVATE hullopt::rans hullopt_warnings)
# Turbulent flat plate: C_F against Schoenherr over Rn, the log-layer profile (docs/rans.md).
add_executable(bench_rans_plate bench_plate.cpp)
target_link_libraries(bench_rans_plate PRIVATE hullopt::rans hullopt_warnings)
# A hull grid written by `hullopt grid` (docs/benchmarks.md: the V parent with SST and BL).
add_executable(bench_rans_hull bench_hull.cpp)
target_link_libraries(bench_rans_hull PRIVATE hullopt::rans hullopt_warnings)
# Baldwin-Lomax's F_max / F_wake / crossover per stern wall line on a hull grid (docs/rans.md).
add_executable(bench_rans_bl_lines bench_bl_lines.cpp)
target_link_libraries(bench_rans_bl_lines PRIVATE hullopt::rans hullopt_warnings)
