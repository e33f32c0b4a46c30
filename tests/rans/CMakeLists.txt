# RANS solver tests: small grids built in the tests (docs/rans.md lists what each validates).
hullopt_test(test_rans_laminar SOURCES test_laminar.cpp LIBS hullopt::rans LABELS rans)
hullopt_test(test_rans_turbulent SOURCES test_turbulent.cpp LIBS hullopt::rans LABELS rans)
hullopt_test(test_rans_order SOURCES test_order.cpp LIBS hullopt::rans LABELS rans)

hullopt_test(test_rans_solver SOURCES test_solver.cpp LIBS hullopt::rans LABELS rans)
# The automatic pressure relaxation: stall rule on histories, the drop, restart, explicit values.
hullopt_test(test_rans_relaxation SOURCES test_relaxation.cpp LIBS hullopt::rans LABELS rans)
# The command line, run as a user would; skips when the hullopt executable was not built.
hullopt_test(test_rans_cli SOURCES test_cli.cpp LIBS hullopt::rans nlohmann_json::nlohmann_json LABELS rans)
if(TARGET hullopt)
  add_dependencies(test_rans_cli hullopt)
endif()
# Wigley double body (3132 iterations, ~17-40 s in Release depending on load): slow.
hullopt_test(test_rans_wigley SOURCES test_wigley.cpp LIBS hullopt::rans LABELS rans slow)
# k-omega SST plates (Schoenherr, log law, grid independence, laminar limit, wall distance).
hullopt_test(test_rans_sst SOURCES test_sst.cpp LIBS hullopt::rans LABELS rans)
