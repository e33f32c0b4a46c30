# End-to-end tests of the hull layer on real files and of the hullopt command line.
hullopt_test(test_hull_reference SOURCES test_hull_reference.cpp
             LIBS hullopt::nurbs hullopt::iges hullopt_occt LABELS app)
hullopt_test(test_hull_cli SOURCES test_hull_cli.cpp LIBS nlohmann_json::nlohmann_json LABELS app)
add_dependencies(test_hull_cli hullopt)
# Design studies (issue 9): study file, correlation, pipeline stages; the CLI end to end.
if(TARGET hullopt_study AND TARGET hullopt_optimizer AND TARGET hullopt_zigzag)
  hullopt_test(test_study SOURCES test_study.cpp LIBS hullopt::study LABELS app study)
  hullopt_test(test_verification SOURCES test_verification.cpp LIBS hullopt::study LABELS app study)
  hullopt_test(test_streamlines SOURCES test_streamlines.cpp LIBS hullopt::study LABELS app study)
  hullopt_test(test_verify_cli SOURCES test_verify_cli.cpp LABELS app study)
  add_dependencies(test_verify_cli hullopt)
  # Runs real studies (a kill -9 and resume among them): about 45 s in Release on 2 cores.
  hullopt_test(test_study_cli SOURCES test_study_cli.cpp LIBS hullopt::study nlohmann_json::nlohmann_json
               LABELS app study slow)
  add_dependencies(test_study_cli hullopt)
  if(HULLOPT_WITH_MPI AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
    target_compile_definitions(test_study_cli PRIVATE HULLOPT_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  # Every stage on the V parent's coarse grid (towed RANS to convergence, self-propulsion): ~1 min.
  hullopt_test(test_study_cfd SOURCES test_study_cfd.cpp LIBS hullopt::study nlohmann_json::nlohmann_json
               LABELS app study slow)
endif()
