# Manoeuvring: the MMG standard method and the standard manoeuvres (docs/zigzag.md).
hullopt_module(zigzag
  SOURCES src/ship.cpp src/mmg.cpp src/manoeuvre.cpp src/imo.cpp src/kijima.cpp src/toml_ship.cpp
  PRIVATE_DEPS tomlplusplus::tomlplusplus)
