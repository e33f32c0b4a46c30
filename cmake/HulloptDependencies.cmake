# Every dependency is a Debian 12 package installed by scripts/install-deps.sh (docs/dependencies.md).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(NLopt REQUIRED)
find_package(assimp REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)
find_package(TBB REQUIRED)  # OCCT 7.6's CMake config refers to TBB targets
find_package(OpenCASCADE REQUIRED)
if(HULLOPT_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# OCCT as one SYSTEM interface target so its headers never trip our warnings; only iges/ links it.
add_library(hullopt_occt INTERFACE)
target_include_directories(hullopt_occt SYSTEM INTERFACE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(hullopt_occt INTERFACE TKIGES TKXSBase TKBRep TKGeomBase TKG3d TKG2d TKMath
                      TKernel TKTopAlgo TKGeomAlgo TKShHealing TKBO TKPrim TKMesh)

# Eigen's headers as SYSTEM as well.
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_eigen_inc}")
