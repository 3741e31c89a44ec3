cmake_minimum_required(VERSION 3.20)
project(vibrobed VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
option(VIBROBED_NATIVE "Optimise for this machine's CPU (-march=native); off keeps the binary portable" OFF)
option(VIBROBED_TESTS "Build the tests" ON)

# Determinism: no fast-math, no fused multiply-add contraction (results must not depend on the compiler's choice).
# -fno-trapping-math changes no value (rounding and operation order stay IEEE-exact); it only lets the compiler
# turn selects on floating-point compares into vector blends, which the per-particle sweep needs to vectorise.
add_compile_options(-ffp-contract=off -fno-fast-math -fno-trapping-math -Wall -Wextra -Wno-unused-parameter)
if(VIBROBED_NATIVE)
  add_compile_options(-march=native)
endif()

# The commit the build is made from (summary.json, index.json, vibrobed --version), checked at every build by
# cmake/version.cmake ("unknown" outside git; "-dirty" with uncommitted changes to tracked files).
find_package(Git QUIET)
set(VB_VERSION_ARGS -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/core/version.hpp
    -DTEMPLATE=${PROJECT_SOURCE_DIR}/src/core/version.hpp.in -DPROJECT_VERSION=${PROJECT_VERSION}
    -DGIT=${GIT_EXECUTABLE})
execute_process(COMMAND ${CMAKE_COMMAND} ${VB_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake)
add_custom_target(vb_version ALL COMMAND ${CMAKE_COMMAND} ${VB_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
                  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/core/version.hpp
                  COMMENT "version.hpp: the commit being built")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(src)
if(VIBROBED_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
