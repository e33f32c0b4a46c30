# bench_optimizer: hypervolume and IGD over seeds against pagmo2's NSGA-II (when libpagmo-dev is
# installed), SLSQP evaluation counts, and the engine's and database's overhead per evaluation.
add_executable(bench_optimizer bench_optimizer.cpp)
target_link_libraries(bench_optimizer PRIVATE hullopt::optimizer hullopt_warnings)
target_compile_definitions(bench_optimizer PRIVATE HULLOPT_SHARED_DIR="${HULLOPT_SHARED_DIR}")
find_package(pagmo QUIET)
if(pagmo_FOUND)
  target_link_libraries(bench_optimizer PRIVATE Pagmo::pagmo)
  target_compile_definitions(bench_optimizer PRIVATE HULLOPT_HAVE_PAGMO=1)
  message(STATUS "bench_optimizer: comparing with pagmo2 ${pagmo_VERSION}")
else()
  message(STATUS "bench_optimizer: pagmo2 not found (apt install libpagmo-dev), no comparison")
endif()
