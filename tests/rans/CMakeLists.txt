# RANS solver tests: small grids built in the tests (docs/rans.md lists what each validates).
hullopt_test(test_rans_laminar SOURCES test_laminar.cpp LIBS hullopt::rans LABELS rans)
hullopt_test(test_rans_turbulent SOURCES test_turbulent.cpp LIBS hullopt::rans LABELS rans)
hullopt_test(test_rans_order SOURCES test_order.cpp LIBS hullopt::rans LABELS rans)
