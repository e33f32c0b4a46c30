# The only module that sees OpenCASCADE (DESIGN.md §5): IGES read and write.
hullopt_module(iges
  SOURCES src/iges.cpp
  PUBLIC_DEPS hullopt::nurbs
  PRIVATE_DEPS hullopt_occt)
