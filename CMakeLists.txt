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

# The commit the build is configured from (summary.json, index.json, vibrobed --version); "unknown" outside git.
set(VB_GIT_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE vb_commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE vb_git_rc)
  if(vb_git_rc EQUAL 0 AND NOT vb_commit STREQUAL "")
    set(VB_GIT_COMMIT ${vb_commit})
  endif()
endif()
configure_file(src/core/version.hpp.in ${PROJECT_BINARY_DIR}/generated/core/version.hpp @ONLY)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(src)
if(VIBROBED_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
