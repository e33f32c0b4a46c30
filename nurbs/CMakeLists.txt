hullopt_module(nurbs
  SOURCES
    src/bspline.cpp src/evaluate.cpp src/project.cpp src/trim.cpp src/modify.cpp src/fit.cpp
    src/measure.cpp src/tessellate.cpp src/intersect.cpp src/frame.cpp src/hydrostatics.cpp
    src/generate.cpp src/blend.cpp src/modify_hull.cpp
    src/fairness.cpp src/refit.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
