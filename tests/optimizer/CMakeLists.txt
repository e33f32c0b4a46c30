hullopt_test(hullopt_optimizer_tests
  SOURCES test_pareto.cpp test_problems.cpp test_algorithms.cpp test_sqp.cpp test_evaluator.cpp
          test_study.cpp test_exec.cpp
  LIBS hullopt::optimizer
  LABELS optimizer)

# The command-line tests run the built hullopt executable.
if(TARGET hullopt)
  hullopt_test(hullopt_optimizer_cli_tests
    SOURCES test_cli.cpp
    LIBS hullopt::optimizer nlohmann_json::nlohmann_json
    LABELS optimizer)
  add_dependencies(hullopt_optimizer_cli_tests hullopt)
  if(HULLOPT_WITH_MPI AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
    target_compile_definitions(hullopt_optimizer_cli_tests PRIVATE
      HULLOPT_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()
