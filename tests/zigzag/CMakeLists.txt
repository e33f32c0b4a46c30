hullopt_test(test_zigzag_mmg SOURCES test_mmg.cpp LIBS hullopt::zigzag LABELS zigzag)
hullopt_test(test_zigzag_manoeuvre SOURCES test_manoeuvre.cpp LIBS hullopt::zigzag LABELS zigzag)
hullopt_test(test_zigzag_kijima SOURCES test_kijima.cpp LIBS hullopt::zigzag LABELS zigzag)
hullopt_test(test_zigzag_toml SOURCES test_toml.cpp LIBS hullopt::zigzag LABELS zigzag)
# The command line, run as a user would; skips when the hullopt executable was not built.
hullopt_test(test_zigzag_cli SOURCES test_cli.cpp LIBS hullopt::zigzag nlohmann_json::nlohmann_json
             LABELS zigzag)
if(TARGET hullopt)
  add_dependencies(test_zigzag_cli hullopt)
endif()
