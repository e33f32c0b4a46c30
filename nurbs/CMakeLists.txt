hullopt_module(nurbs
  SOURCES
    src/bspline.cpp src/evaluate.cpp src/project.cpp src/trim.cpp
  PUBLIC_DEPS Eigen3::Eigen)
