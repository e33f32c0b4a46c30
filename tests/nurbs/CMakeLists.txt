hullopt_test(test_nurbs_kernel SOURCES test_kernel.cpp LIBS hullopt::nurbs LABELS nurbs)
