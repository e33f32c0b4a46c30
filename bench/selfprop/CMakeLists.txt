if(TARGET hullopt_rans AND TARGET hullopt_gridgen)
  add_executable(bench_selfprop bench_selfprop.cpp)
  target_link_libraries(bench_selfprop PRIVATE hullopt::selfprop hullopt::rans hullopt::gridgen
                        hullopt::nurbs fmt::fmt hullopt_warnings)
endif()
