find_package(GTest REQUIRED)
include(GoogleTest)

set(VB_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One binary per tier; each test carries its tier as a CTest label.
function(vb_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vb_app vb_scene vb_dem vb_io vb_core GTest::gtest_main
                        tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE VB_TEST_DATA="${VB_TEST_DATA}"
                             VB_BINARY="$<TARGET_FILE:vibrobed>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

vb_test(test_unit unit unit/test_contact.cpp unit/test_scene.cpp unit/test_checkpoint.cpp unit/test_neighbor.cpp
        unit/test_block_error.cpp unit/test_npy.cpp)
vb_test(test_physics physics physics/test_collisions.cpp physics/test_seam.cpp physics/test_static.cpp
        physics/test_balance.cpp)
vb_test(test_regression regression regression/test_reference_forces.cpp)
vb_test(test_determinism determinism regression/test_determinism.cpp)
vb_test(test_stability stability stability/test_hard_cases.cpp stability/test_fuzz.cpp)

add_test(NAME cli.resume_equivalence COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_equivalence.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_resume)
set_tests_properties(cli.resume_equivalence PROPERTIES LABELS determinism)
add_test(NAME cli.bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_bad)
set_tests_properties(cli.bad_input PROPERTIES LABELS unit)
