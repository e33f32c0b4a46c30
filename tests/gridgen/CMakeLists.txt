# Grid generator: quality gate, first-cell height, writers, surface grid on the NURBS, pictures.
hullopt_test(test_gridgen SOURCES test_gridgen.cpp test_svg.cpp test_cap_map.cpp LIBS hullopt::gridgen LABELS gridgen)
target_include_directories(test_gridgen PRIVATE ${PROJECT_SOURCE_DIR}/gridgen/src)
# Poisson solver with wall control functions: coaxial-cylinder gap, fixed points.
hullopt_test(test_grid_elliptic SOURCES test_elliptic.cpp LIBS hullopt::gridgen LABELS gridgen)
target_include_directories(test_grid_elliptic PRIVATE ${PROJECT_SOURCE_DIR}/gridgen/src)
hullopt_test(test_grid_cli SOURCES test_grid_cli.cpp LIBS nlohmann_json::nlohmann_json LABELS gridgen)
add_dependencies(test_grid_cli hullopt)
# Design box of Table III: a fast six-design subset, and the full 36-design factorial as `slow`.
hullopt_test(test_grid_designs SOURCES test_grid_designs.cpp LIBS hullopt::gridgen LABELS gridgen)
hullopt_test(test_grid_designs_full SOURCES test_grid_designs.cpp LIBS hullopt::gridgen
  LABELS gridgen slow)
target_compile_definitions(test_grid_designs_full PRIVATE HULLOPT_DESIGN_BOX_FULL)
# The same six designs (and, slow, the 36) with the Poisson elliptic step against the Laplace one.
hullopt_test(test_grid_designs_poisson SOURCES test_grid_designs.cpp LIBS hullopt::gridgen
  LABELS gridgen)
target_compile_definitions(test_grid_designs_poisson PRIVATE HULLOPT_DESIGN_BOX_POISSON)
hullopt_test(test_grid_designs_full_poisson SOURCES test_grid_designs.cpp LIBS hullopt::gridgen
  LABELS gridgen slow)
target_compile_definitions(test_grid_designs_full_poisson PRIVATE HULLOPT_DESIGN_BOX_POISSON
  HULLOPT_DESIGN_BOX_FULL)
# OpenFOAM polyMesh export, checked by an own reader and by OpenFOAM's checkMesh when installed.
hullopt_test(test_openfoam SOURCES test_openfoam.cpp LIBS hullopt::gridgen LABELS gridgen)
# The same factorial at the medium level (80 x 48 x 52 cells, the paper's optimization grid).
hullopt_test(test_grid_designs_medium SOURCES test_grid_designs.cpp LIBS hullopt::gridgen
  LABELS gridgen slow)
target_compile_definitions(test_grid_designs_medium PRIVATE HULLOPT_DESIGN_BOX_MEDIUM)
# The fine level (113 x 68 x 74 cells) of both parents through the whole gate.
hullopt_test(test_grid_fine SOURCES test_grid_fine.cpp LIBS hullopt::gridgen LABELS gridgen slow)
# The shared KVLCC2 and KCS hulls (skipped when ../shared is absent).
hullopt_test(test_grid_reference SOURCES test_grid_reference.cpp LIBS hullopt::gridgen hullopt::iges
  LABELS gridgen slow)
target_include_directories(test_grid_reference PRIVATE ${PROJECT_SOURCE_DIR}/gridgen/src)
