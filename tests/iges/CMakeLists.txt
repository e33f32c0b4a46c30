# IGES import/export and the NURBS kernel cross-checked against OpenCASCADE. Tests may use OCCT
# directly as the oracle (only the iges library's headers must stay OCCT-free). One label each:
# hullopt_test passes LABELS through gtest_discover_tests, which keeps only a list's first item.
hullopt_test(test_iges
  SOURCES test_iges_roundtrip.cpp test_iges_reference.cpp test_iges_bad_input.cpp
  LIBS hullopt::iges hullopt::nurbs hullopt_occt
  LABELS iges)
hullopt_test(test_iges_fuzz
  SOURCES test_iges_fuzz.cpp
  LIBS hullopt::iges hullopt::nurbs hullopt_occt
  LABELS iges)
hullopt_test(test_nurbs_occt
  SOURCES test_nurbs_occt.cpp
  LIBS hullopt::nurbs hullopt_occt
  LABELS iges)
