hullopt_test(test_selfprop_open_water SOURCES test_open_water.cpp LIBS hullopt::selfprop LABELS selfprop)
hullopt_test(test_selfprop_propeller SOURCES test_propeller.cpp LIBS hullopt::selfprop LABELS selfprop)
hullopt_test(test_selfprop_body_force SOURCES test_body_force.cpp LIBS hullopt::selfprop LABELS selfprop)
hullopt_test(test_selfprop_blade_element SOURCES test_blade_element.cpp LIBS hullopt::selfprop LABELS selfprop)
hullopt_test(test_selfprop_powering SOURCES test_powering.cpp LIBS hullopt::selfprop LABELS selfprop)
hullopt_test(test_selfprop_loop SOURCES test_loop.cpp LIBS hullopt::selfprop LABELS selfprop)
if(TARGET hullopt_rans AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/test_rans.cpp")
  # One ctest entry with both labels set directly (the discovered tests of hullopt_test keep only
  # the first label with CMake 3.25's gtest_discover_tests).
  add_executable(test_selfprop_rans test_rans.cpp)
  target_link_libraries(test_selfprop_rans PRIVATE hullopt::selfprop hullopt::rans hullopt_warnings
                        GTest::gtest_main)
  target_compile_definitions(test_selfprop_rans PRIVATE HULLOPT_SHARED_DIR="${HULLOPT_SHARED_DIR}"
                             HULLOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HULLOPT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME selfprop_rans_actuator_disk COMMAND test_selfprop_rans)
  set_tests_properties(selfprop_rans_actuator_disk PROPERTIES LABELS "selfprop;slow" TIMEOUT 900)
endif()
# The command line, run as a user would; skips when the hullopt executable was not built.
hullopt_test(test_selfprop_cli SOURCES test_cli.cpp LIBS hullopt::selfprop LABELS selfprop)
if(TARGET hullopt)
  add_dependencies(test_selfprop_cli hullopt)
endif()
if(TARGET hullopt_rans AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/test_interactive_rans.cpp")
  # The interactive propeller in the RANS (port/starboard asymmetry); slow, like the case above.
  add_executable(test_selfprop_interactive_rans test_interactive_rans.cpp)
  target_link_libraries(test_selfprop_interactive_rans PRIVATE hullopt::selfprop hullopt::rans
                        hullopt_warnings GTest::gtest_main)
  add_test(NAME selfprop_interactive_rans_asymmetry COMMAND test_selfprop_interactive_rans)
  set_tests_properties(selfprop_interactive_rans_asymmetry PROPERTIES LABELS "selfprop;slow"
                       TIMEOUT 900)
endif()
hullopt_test(test_selfprop_vortex SOURCES test_vortex_induction.cpp LIBS hullopt::selfprop LABELS selfprop)
