# End-to-end tests of the hull layer on real files and of the hullopt command line.
hullopt_test(test_hull_reference SOURCES test_hull_reference.cpp
             LIBS hullopt::nurbs hullopt::iges hullopt_occt LABELS app)
hullopt_test(test_hull_cli SOURCES test_hull_cli.cpp LIBS nlohmann_json::nlohmann_json LABELS app)
add_dependencies(test_hull_cli hullopt)
