# Self-propulsion simulator: open-water models, body-force propeller, ship-point loop, powering
# (docs/selfprop.md). The RANS adapter is built when the rans module is there.
set(selfprop_sources src/bseries_table.cpp src/open_water.cpp src/roots.cpp src/propeller.cpp
    src/body_force.cpp src/blade_element.cpp src/interactive.cpp src/vortex_induction.cpp src/powering.cpp src/self_propulsion.cpp src/result_io.cpp)
set(selfprop_public Eigen3::Eigen nlohmann_json::nlohmann_json)
if(TARGET hullopt_rans)
  list(APPEND selfprop_sources src/rans_flow.cpp)
  list(APPEND selfprop_public hullopt::rans)
endif()
hullopt_module(selfprop
  SOURCES ${selfprop_sources}
  PUBLIC_DEPS ${selfprop_public}
  PRIVATE_DEPS fmt::fmt tomlplusplus::tomlplusplus)
if(TARGET hullopt_rans)
  target_compile_definitions(hullopt_selfprop PUBLIC HULLOPT_SELFPROP_HAVE_RANS=1)
endif()
