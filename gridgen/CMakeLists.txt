# Structured grids: the grid type, the O-O hull grid generator, quality metrics, writers.
hullopt_module(gridgen
  SOURCES src/structured_grid.cpp src/surface_grid.cpp src/cap_map.cpp src/hull_grid.cpp src/elliptic.cpp src/volume_repair.cpp src/quality.cpp src/writers.cpp src/openfoam.cpp
    src/svg.cpp
  PUBLIC_DEPS hullopt::nurbs Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
