cmake_minimum_required(VERSION 3.25)
project(hullopt VERSION 0.1.0 DESCRIPTION "CFD-based multi-objective hull-form optimization"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HULLOPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HULLOPT_BUILD_TESTS "Build the unit tests" ON)
option(HULLOPT_BUILD_BENCH "Build the benchmark programs" ON)
option(HULLOPT_WITH_MPI "Build the MPI master-worker evaluator when MPI is found" ON)

include(cmake/HulloptWarnings.cmake)
include(cmake/HulloptDependencies.cmake)

# Where the tests find ../shared (present in CI and developer checkouts, absent in a user's clone).
set(HULLOPT_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder beside the project")

add_subdirectory(nurbs)
add_subdirectory(iges)
foreach(module gridgen rans selfprop zigzag optimizer)
  if(EXISTS "${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(app)

if(HULLOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HULLOPT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
