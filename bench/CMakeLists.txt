# Benchmark programs: they print measured figures; docs/benchmarks.md records them.
foreach(module nurbs iges gridgen rans selfprop zigzag optimizer app)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
