# Structured grids: the grid type, the O-O hull grid generator, quality metrics, writers.
hullopt_module(gridgen
  SOURCES src/structured_grid.cpp
  PUBLIC_DEPS hullopt::nurbs Eigen3::Eigen)
