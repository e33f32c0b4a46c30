# optimizer/: pure optimization (no ship words): algorithms, Pareto tools, evaluators, study database.
set(optimizer_sources
  src/problem.cpp src/pareto.cpp src/test_problems.cpp src/operators.cpp src/nsga2.cpp
  src/moga.cpp src/sqp.cpp src/evaluator.cpp src/study_db.cpp src/study.cpp src/exec_problem.cpp src/export.cpp)
hullopt_module(optimizer SOURCES ${optimizer_sources}
  PUBLIC_DEPS Threads::Threads
  PRIVATE_DEPS NLopt::nlopt SQLite::SQLite3 tomlplusplus::tomlplusplus)

# The MPI master-worker evaluator, when MPI is wanted and found.
if(HULLOPT_WITH_MPI AND MPI_CXX_FOUND)
  target_sources(hullopt_optimizer PRIVATE src/mpi_evaluator.cpp)
  target_link_libraries(hullopt_optimizer PUBLIC MPI::MPI_CXX)
  target_compile_definitions(hullopt_optimizer PUBLIC HULLOPT_OPT_HAVE_MPI=1)
endif()
