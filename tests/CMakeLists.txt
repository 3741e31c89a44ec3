find_package(GTest REQUIRED)
include(GoogleTest)

set(VB_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One binary per tier; each test carries its tier as a CTest label.
function(vb_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vb_pipeline vb_scene vb_dem vb_io vb_core GTest::gtest_main
                        tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE VB_TEST_DATA="${VB_TEST_DATA}"
                             VB_BINARY="$<TARGET_FILE:vibrobed>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

vb_test(test_unit unit unit/test_contact.cpp unit/test_occupancy.cpp unit/test_scene.cpp unit/test_checkpoint.cpp unit/test_neighbor.cpp
        unit/test_cells.cpp unit/test_kernels.cpp unit/test_schedule.cpp
        unit/test_block_error.cpp unit/test_npy.cpp unit/test_vti.cpp)
vb_test(test_physics physics physics/test_collisions.cpp physics/test_seam.cpp physics/test_static.cpp
        physics/test_balance.cpp physics/test_friction.cpp)
# Issue 25 §2: a heap's frictional repose per μ against stored regression values (tests/data/repose.txt).
vb_test(test_repose physics physics/test_repose.cpp)
vb_test(test_regression regression regression/test_reference_cases.cpp)
vb_test(test_determinism determinism regression/test_determinism.cpp)
vb_test(test_stats unit stats/test_binning.cpp stats/test_rotation_stats.cpp stats/test_accumulators.cpp stats/test_claims.cpp
        stats/test_claims_rules.cpp stats/test_replicas.cpp stats/test_claims_errors.cpp
        stats/test_motion.cpp stats/test_measures.cpp stats/test_band_errors.cpp stats/test_gap_k.cpp)
target_link_libraries(test_stats PRIVATE vb_stats)
vb_test(test_stats_run physics stats/test_stats_run.cpp)
# Issue 24: held pairs (the constraint, the force at a separation the pair cannot feel) and both forces.
vb_test(test_held_pair physics stats/test_held_pair.cpp)
vb_test(test_plan unit plan/test_plan.cpp plan/test_figure_size.cpp)
vb_test(test_plan_run regression plan/test_plan_run.cpp)
vb_test(test_stability stability stability/test_hard_cases.cpp stability/test_fuzz.cpp)
# bench accuracy's statistics axis: the σ(T) fit and the plan reading the curve (unit), a short real run (physics).
vb_test(test_statistics_curve unit plan/test_statistics_curve.cpp)
vb_test(test_statistics_curve_run physics stats/test_statistics_curve_run.cpp)
# The one test of a bench's own measurement: it links the bench library, which the other tests do not.
target_link_libraries(test_statistics_curve_run PRIVATE vb_bench)
# Issue 23: 20 replicas of the small bed, their spread against each replica's errors (about a minute).
vb_test(test_calibration physics stats/test_calibration.cpp)
target_link_libraries(test_calibration PRIVATE vb_bench)

add_test(NAME cli.resume_equivalence COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_equivalence.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_resume)
set_tests_properties(cli.resume_equivalence PROPERTIES LABELS determinism)
# Statistics of an earlier vibrobed (layout 5, no K_z): analysed, never continued or merged with this one's.
add_test(NAME cli.old_statistics COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/old_statistics.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_old_statistics)
set_tests_properties(cli.old_statistics PROPERTIES LABELS cli)
add_test(NAME cli.bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_bad)
set_tests_properties(cli.bad_input PROPERTIES LABELS unit)
# Hostile input (issue 14): memory, flags, names and paths, compare's inputs, messages, two runs in one folder.
add_test(NAME cli.hostile_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_input.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_hostile)
set_tests_properties(cli.hostile_input PROPERTIES LABELS unit TIMEOUT 300)
# The second hostile probe (issue 27): physics attributes, step counts, output collisions, disk space, flags.
add_test(NAME cli.probe_numbers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/probe_numbers.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_probe_numbers)
set_tests_properties(cli.probe_numbers PROPERTIES LABELS cli TIMEOUT 300)
# Run folders under a hostile probe (issue 27): what --out may be, links and FIFOs as run.lock, SIGHUP, locks of
# merge/analyze/render, outputs over inputs, scene file names, the shared reference cache.
add_test(NAME cli.probe_folders COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/probe_folders.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_probe_folders)
set_tests_properties(cli.probe_folders PROPERTIES LABELS cli TIMEOUT 180)
add_test(NAME cli.signal_stop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/signal_stop.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_signal)
set_tests_properties(cli.signal_stop PROPERTIES LABELS unit TIMEOUT 120)
# Issue 27's probes of what the outputs say (fields written as one unit, killed at every rename; block length
# of a shortened run; --seconds of 0 cycles; merging an interrupted run; analyze's reference; temporaries).
# kill_at_rename: an LD_PRELOAD shim that SIGKILLs a process at its N-th rename (VB_KILL_AT_RENAME=N).
enable_language(C)
add_library(kill_at_rename MODULE cli/kill_at_rename.c)
target_link_libraries(kill_at_rename PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(kill_at_rename PROPERTIES PREFIX "")
add_test(NAME cli.probe_fields COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/probe_fields.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_probe_fields $<TARGET_FILE:kill_at_rename>)
set_tests_properties(cli.probe_fields PROPERTIES LABELS cli TIMEOUT 300)
# Issue 28 §6: exit codes and messages of usage errors, check --strict, Ctrl-C while settling, a resumed
# run's name, DIR/log.csv across a resume, figure file extensions.
add_test(NAME cli.conventions COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_conventions.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_conventions)
set_tests_properties(cli.conventions PROPERTIES LABELS cli TIMEOUT 300)
# Issue 28 §5: `vibrobed export` of a finished run (particles at its checkpoint, fields), its refusals.
add_test(NAME cli.export_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_run.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_export_run)
set_tests_properties(cli.export_run PROPERTIES LABELS cli TIMEOUT 120)
# Issue 25 §3: the particle exports of a frictional run carry ω and θ; a frictionless run's do not.
add_test(NAME cli.export_rotation COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_rotation.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_export_rotation)
set_tests_properties(cli.export_rotation PROPERTIES LABELS cli TIMEOUT 180)
# Issue 28 §5: particle snapshots at chosen drive phases (export.phases).
add_test(NAME cli.export_phases COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_phases.sh
         $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/cli_export_phases)
set_tests_properties(cli.export_phases PROPERTIES LABELS cli TIMEOUT 180)
# The published campaign results (docs/results) redraw their figures pixel for pixel (issue 15).
add_test(NAME results.regenerate COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/results_regenerate.sh
         $<TARGET_FILE:vibrobed> ${PROJECT_SOURCE_DIR}/docs/results ${CMAKE_CURRENT_BINARY_DIR}/results_regenerate
         two09 one09 many09)
set_tests_properties(results.regenerate PROPERTIES LABELS "regression;image" SKIP_RETURN_CODE 77 TIMEOUT 300)

# Renderer (label unit: PNG, compare, colormaps, fields, embedded shaders; label image: OSMesa on llvmpipe,
# golden images in tests/golden/, frame sink, render/compare commands). scripts/regenerate rewrites the goldens (VB_REGENERATE=1).
function(vb_render_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vb_synthetic vb_render vb_io vb_core GTest::gtest_main PkgConfig::PNG)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/render)
  target_compile_definitions(${name} PRIVATE VB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             VB_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
                             VB_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/render_out" VB_BINARY="$<TARGET_FILE:vibrobed>")
  add_dependencies(${name} vibrobed)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT "GALLIUM_DRIVER=llvmpipe"
                       DISCOVERY_TIMEOUT 60)
endfunction()
vb_render_test(test_render_unit unit render/test_png.cpp render/test_compare.cpp render/test_colormap.cpp
               render/test_fields.cpp
               render/test_underlay.cpp)
vb_render_test(test_render_image image render/test_gl.cpp render/test_golden.cpp render/test_footer.cpp render/test_frames.cpp render/test_print.cpp
               render/test_rotation_mark.cpp
               render/test_cli.cpp)
vb_test(test_render_adapter unit render/test_particle_view.cpp)

# The interactive viewer: view.toml, input, scripted ImGui input against a golden image, replay (label image);
# the HTTP server's robustness (label unit; loopback only).
vb_render_test(test_viewer image viewer/test_viewer.cpp viewer/test_viewer_marks.cpp)
target_link_libraries(test_viewer PRIVATE vb_viewer)
target_compile_definitions(test_viewer PRIVATE VB_TEST_DATA="${VB_TEST_DATA}")
vb_render_test(test_viewer_server unit viewer/test_server.cpp)
target_link_libraries(test_viewer_server PRIVATE vb_viewer PkgConfig::HTTPLIB)
add_executable(viewer_fixture viewer/fixture.cpp)
target_link_libraries(viewer_fixture PRIVATE vb_synthetic vb_render vb_io vb_core)

# End to end in Debian's headless Chromium through playwright-core (tests/browser; scripts/setup --with-browser
# installs both). Exit 77 = skipped, with the reason printed, when either is missing.
find_program(VB_NODE node)
if(VB_NODE)
  add_test(NAME browser.viewer COMMAND ${VB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer.test.mjs
           $<TARGET_FILE:vibrobed> $<TARGET_FILE:viewer_fixture> ${CMAKE_CURRENT_BINARY_DIR}/browser_run)
else()
  add_test(NAME browser.viewer COMMAND sh -c "echo 'SKIPPED: node (Node.js) is not installed'; exit 77")
endif()
set_tests_properties(browser.viewer PROPERTIES LABELS image SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE)
add_test(NAME cli.serve_live COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/serve_live.sh $<TARGET_FILE:vibrobed>
         ${CMAKE_CURRENT_BINARY_DIR}/cli_serve)
set_tests_properties(cli.serve_live PROPERTIES LABELS image TIMEOUT 180)

# MPI ensembles (label mpi): bit-identical to threads and to merged array members, kill −9 + --resume, a failing
# rank ends the job. Skipped (exit 77, with the reason) without MPI built in or without mpirun.
add_test(NAME cli.mpi COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi.sh $<TARGET_FILE:vibrobed>
         ${CMAKE_CURRENT_BINARY_DIR}/cli_mpi)
set_tests_properties(cli.mpi PROPERTIES LABELS mpi SKIP_RETURN_CODE 77 TIMEOUT 300)

# Fuzz targets in their sanitizer build (clang++, libFuzzer, ASan + UBSan; scripts/fuzz): built once, then each
# runs VB_FUZZ_SECONDS (30) over its corpus in tests/fuzz/corpus. Skipped (77) without clang's libFuzzer.
add_test(NAME fuzz.build COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz --build ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz.build PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_targets SKIP_RETURN_CODE 77 TIMEOUT 1200)
foreach(target scene http head png runfolder)
  add_test(NAME fuzz.${target} COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz --run ${target} ${CMAKE_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_targets SKIP_RETURN_CODE 77
                       TIMEOUT 300)
endforeach()

# The Python loader (python/vibrobed) against a real run: Debian's /usr/bin/python3 with python3-numpy (xarray
# optional: its test is skipped without it). Skipped (77) when numpy is missing.
add_test(NAME python.loader COMMAND sh -c "/usr/bin/python3 -c 'import numpy' 2>/dev/null || { echo 'SKIPPED: /usr/bin/python3 has no numpy (apt-get install python3-numpy)'; exit 77; }; exec /usr/bin/python3 \"$0\" \"$1\" \"$2\"" ${CMAKE_CURRENT_SOURCE_DIR}/python/test_loader.py $<TARGET_FILE:vibrobed> ${CMAKE_CURRENT_BINARY_DIR}/python_loader)
set_tests_properties(python.loader PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 300)
# Issue 25 §3: the snapshot readers' omega and theta on hand-written dumps and .vtp files (no simulation).
add_test(NAME python.snapshots_rotation COMMAND sh -c "/usr/bin/python3 -c 'import numpy' 2>/dev/null || { echo 'SKIPPED: /usr/bin/python3 has no numpy (apt-get install python3-numpy)'; exit 77; }; exec /usr/bin/python3 \"$0\" \"$1\"" ${CMAKE_CURRENT_SOURCE_DIR}/python/test_snapshots_rotation.py ${CMAKE_CURRENT_BINARY_DIR}/python_snapshots_rotation)
set_tests_properties(python.snapshots_rotation PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 60)
# The loader's jackknife replicas and vibrobed.jackknife on a synthetic run folder the test writes (closed-form
# errors; no simulation). Skipped (77) when numpy is missing.
add_test(NAME python.jackknife COMMAND sh -c "/usr/bin/python3 -c 'import numpy' 2>/dev/null || { echo 'SKIPPED: /usr/bin/python3 has no numpy (apt-get install python3-numpy)'; exit 77; }; exec /usr/bin/python3 \"$0\" \"$1\"" ${CMAKE_CURRENT_SOURCE_DIR}/python/test_jackknife.py ${CMAKE_CURRENT_BINARY_DIR}/python_jackknife)
set_tests_properties(python.jackknife PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 120)
# scripts/publish-results keeps what it does not publish (docs/results/friction, discussion.md).
add_test(NAME python.publish_keeps COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_publish_keeps.py)
set_tests_properties(python.publish_keeps PROPERTIES LABELS unit TIMEOUT 60)
