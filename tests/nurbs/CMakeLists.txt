hullopt_test(test_nurbs_kernel SOURCES test_kernel.cpp LIBS hullopt::nurbs LABELS nurbs)
hullopt_test(test_nurbs_hydrostatics SOURCES test_hydrostatics.cpp LIBS hullopt::nurbs LABELS nurbs)
hullopt_test(test_nurbs_generate SOURCES test_generate.cpp LIBS hullopt::nurbs LABELS nurbs)
hullopt_test(test_nurbs_frame SOURCES test_frame.cpp LIBS hullopt::nurbs LABELS nurbs)
