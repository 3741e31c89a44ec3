# One library per module; links are PRIVATE except where a module's headers expose another module's types
# (docs/ARCHITECTURE.md: dem sees only core; scene sees core and dem definitions; only app wires modules together).

add_library(vb_core STATIC core/rng.cpp core/hash.cpp core/files.cpp core/field_names.cpp core/quantities.cpp core/occupancy.cpp)
target_include_directories(vb_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(vb_core PUBLIC Eigen3::Eigen)

add_library(vb_dem STATIC dem/params.cpp dem/cells.cpp dem/neighbor.cpp dem/world.cpp dem/pairs.cpp dem/kernels.cpp
            dem/bed.cpp dem/gear.cpp dem/tiles.cpp dem/hold.cpp dem/near_list.cpp dem/cell_order.cpp
            dem/contact_history.cpp dem/friction.cpp)
target_link_libraries(vb_dem PUBLIC vb_core)
# sqrt without the errno branch (changes no value): lets the contact pass vectorise.
target_compile_options(vb_dem PRIVATE -fno-math-errno)

# The one TOML key mechanism (header-only; the modules that read TOML link it).
add_library(vb_keys INTERFACE)
target_link_libraries(vb_keys INTERFACE vb_core tomlplusplus::tomlplusplus)

add_library(vb_scene STATIC scene/scene_def.cpp scene/keys.cpp scene/load.cpp scene/physics.cpp
            scene/outputs.cpp)
target_link_libraries(vb_scene PUBLIC vb_core vb_keys PRIVATE vb_dem tomlplusplus::tomlplusplus)
# scene/physics.hpp returns dem definitions (header-only structs)
target_include_directories(vb_scene INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# PNG files and the renderer (Debian: libpng-dev, libosmesa6-dev, libimgui-dev). GLOBAL: the tests link them too.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET GLOBAL libpng)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)

add_library(vb_io STATIC io/atomic_file.cpp io/checkpoint.cpp io/npy.cpp io/png.cpp io/run_folder.cpp io/run_lock.cpp
            io/snapshots.cpp io/vti.cpp)
target_link_libraries(vb_io PUBLIC vb_core PRIVATE nlohmann_json::nlohmann_json PkgConfig::PNG)

# Renderer (docs/ARCHITECTURE.md, Rendering): OSMesa + GLSL from shaders/ (embedded at build time) + Dear ImGui's OpenGL3 backend,
# built from Debian's libimgui-dev source. Sees core, io and the Field contract only.
set(VB_SHADER_FILES ${PROJECT_SOURCE_DIR}/shaders/disk.vert ${PROJECT_SOURCE_DIR}/shaders/disk.frag
    ${PROJECT_SOURCE_DIR}/shaders/field.vert ${PROJECT_SOURCE_DIR}/shaders/field.frag)
set(VB_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/render/shader_sources.cpp)
list(JOIN VB_SHADER_FILES "|" VB_SHADER_LIST)
add_custom_command(OUTPUT ${VB_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${VB_SHADER_CPP} -DFILES=${VB_SHADER_LIST} -DINCLUDE=render/shader.hpp
          -DNAMESPACE=vb::render::detail -DTYPE=EmbeddedShader -DARRAY=kEmbeddedShaders -DCOUNT=kEmbeddedShaderCount
          -P ${CMAKE_CURRENT_SOURCE_DIR}/core/embed_files.cmake
  DEPENDS ${VB_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/core/embed_files.cmake
  COMMENT "Embedding GLSL sources from shaders/" VERBATIM)
set(VB_IMGUI_OPENGL3_BACKEND /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_opengl3.cpp
    CACHE FILEPATH "Dear ImGui's OpenGL3 backend source (Debian: libimgui-dev)")
if(NOT EXISTS ${VB_IMGUI_OPENGL3_BACKEND})
  message(FATAL_ERROR "ImGui OpenGL3 backend not found at ${VB_IMGUI_OPENGL3_BACKEND}: apt-get install libimgui-dev, "
                      "or set -DVB_IMGUI_OPENGL3_BACKEND=<path to imgui_impl_opengl3.cpp>")
endif()
add_library(vb_render STATIC render/context.cpp render/shader.cpp render/colormap.cpp render/colormap_data.cpp
            render/disks.cpp render/field_layer.cpp render/overlay.cpp render/imgui_backend.cpp render/canvas.cpp
            render/plot.cpp render/markers.cpp render/map_panel.cpp render/field_set.cpp render/figure_map.cpp render/figure_force.cpp render/figure_sweep.cpp render/figure_clusters.cpp render/figure_panels.cpp render/footer.cpp
            render/movie_frame.cpp render/underlay.cpp render/frame_sink.cpp render/compare.cpp
            ${VB_SHADER_CPP})
target_link_libraries(vb_render PUBLIC vb_core vb_io PRIVATE PkgConfig::OSMESA PkgConfig::IMGUI Threads::Threads)
target_include_directories(vb_render PRIVATE ${IMGUI_INCLUDEDIR}/backends)
set_source_files_properties(render/imgui_backend.cpp PROPERTIES
  COMPILE_DEFINITIONS "IMGUI_OPENGL3_BACKEND_SOURCE=\"${VB_IMGUI_OPENGL3_BACKEND}\"" COMPILE_OPTIONS "-w")

# stats sees core and the dem Sample view only (docs/ARCHITECTURE.md); its headers expose dem::Sample.
add_library(vb_stats STATIC stats/config.cpp stats/block_sums.cpp stats/observers.cpp stats/observers_pair.cpp stats/observers_clusters.cpp stats/stats_set.cpp
            stats/eos.cpp stats/analysis.cpp stats/analysis_maps.cpp stats/analysis_pair.cpp stats/block_correlation.cpp
            stats/replicas.cpp stats/measures.cpp stats/claims.cpp stats/claims_errors.cpp stats/claims_decision.cpp stats/student_t.cpp
            stats/claims_paper.cpp stats/claims_rules_bed.cpp stats/claims_rules_force.cpp
            stats/claims_rules_text.cpp stats/claims_measures.cpp)
target_link_libraries(vb_stats PUBLIC vb_core PRIVATE vb_dem)
target_include_directories(vb_stats INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# The interactive viewer (docs/ARCHITECTURE.md): a view of saved or live Fields, an ImGui panel fed with input
# forwarded from a browser, a render thread, and its HTTP backend (Debian: libcpp-httplib-dev). The page in
# viewer/web/ is embedded at build time. Sees core, io and render.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
set(VB_WEB_FILES ${CMAKE_CURRENT_SOURCE_DIR}/viewer/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/viewer/web/viewer.js)
set(VB_WEB_CPP ${CMAKE_CURRENT_BINARY_DIR}/viewer/web_assets.cpp)
list(JOIN VB_WEB_FILES "|" VB_WEB_LIST)
add_custom_command(OUTPUT ${VB_WEB_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${VB_WEB_CPP} -DFILES=${VB_WEB_LIST} -DINCLUDE=viewer/server.hpp
          -DNAMESPACE=vb::viewer::detail -DTYPE=WebAsset -DARRAY=kWebAssets -DCOUNT=kWebAssetCount
          -P ${CMAKE_CURRENT_SOURCE_DIR}/core/embed_files.cmake
  DEPENDS ${VB_WEB_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/core/embed_files.cmake
  COMMENT "Embedding the viewer's page from src/viewer/web" VERBATIM)
add_library(vb_viewer STATIC viewer/view_state.cpp viewer/view_url.cpp viewer/view_frame.cpp viewer/plot_pane.cpp viewer/input.cpp viewer/viewer.cpp viewer/viewer_saves.cpp
            viewer/source.cpp viewer/session.cpp viewer/server.cpp viewer/gate.cpp viewer/request_check.cpp
            ${VB_WEB_CPP})
target_link_libraries(vb_viewer PUBLIC vb_render vb_core vb_io nlohmann_json::nlohmann_json
                      PRIVATE vb_keys PkgConfig::IMGUI PkgConfig::HTTPLIB tomlplusplus::tomlplusplus Threads::Threads)
target_include_directories(vb_viewer INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# Ensembles over MPI (Debian: libopenmpi-dev, openmpi-bin): found at configure time and then built in; without
# it the same interface acts as a job of one rank (mpi/comm_serial.cpp) and everything else builds as before.
option(VIBROBED_MPI "Build MPI ensembles (mpirun -np N vibrobed run --replicas R) when MPI is found" ON)
if(VIBROBED_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
endif()
if(VIBROBED_MPI AND MPI_CXX_FOUND)
  add_library(vb_mpi STATIC mpi/comm_mpi.cpp mpi/launch.cpp)
  target_link_libraries(vb_mpi PUBLIC vb_core PRIVATE MPI::MPI_CXX)
  set(VB_HAVE_MPI ON CACHE INTERNAL "MPI ensembles built in")
  message(STATUS "vibrobed: MPI ensembles built in (MPI ${MPI_CXX_VERSION})")
else()
  add_library(vb_mpi STATIC mpi/comm_serial.cpp mpi/launch.cpp)
  target_link_libraries(vb_mpi PUBLIC vb_core)
  set(VB_HAVE_MPI OFF CACHE INTERNAL "MPI ensembles built in")
  message(STATUS "vibrobed: MPI not found (apt-get install libopenmpi-dev): ensembles run on threads only, "
                 "the mpi tests are skipped")
endif()
target_include_directories(vb_mpi INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# The synthetic bed and Fields of the golden-image tests and `bench render` (not part of the shipped renderer).
add_library(vb_synthetic STATIC synthetic/synthetic.cpp)
target_link_libraries(vb_synthetic PUBLIC vb_render vb_core)

# The pipeline: the resolved scene, the one run loop (Schedule with triggered sinks), trajectories and replica
# sets, the plan and its execution in memory, statistics on disk, movie and snapshot sinks, figures.
# VB_SOURCE_DIR: where a binary finds assets/accuracy/statistics.json when it is not inside the source tree.
add_library(vb_pipeline STATIC pipeline/schedule.cpp pipeline/resolved.cpp pipeline/trajectory.cpp pipeline/trajectory_sinks.cpp pipeline/run.cpp pipeline/ensemble_protocol.cpp
            pipeline/stats_io.cpp pipeline/plan.cpp pipeline/plan_outputs.cpp pipeline/plan_report.cpp pipeline/plan_throughput.cpp pipeline/execute.cpp pipeline/output_sinks.cpp
            pipeline/figures.cpp pipeline/export_run.cpp pipeline/snapshot_phases.cpp pipeline/particle_view.cpp pipeline/statistics_curve.cpp pipeline/provenance.cpp)
target_link_libraries(vb_pipeline PUBLIC vb_core vb_dem vb_scene vb_stats vb_render vb_mpi
                      nlohmann_json::nlohmann_json PRIVATE vb_io Threads::Threads)
target_include_directories(vb_pipeline INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
set_source_files_properties(pipeline/statistics_curve.cpp PROPERTIES
  COMPILE_DEFINITIONS "VB_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# The benches (`vibrobed bench`): linked by the program, not by the tests.
add_library(vb_bench STATIC bench/bench.cpp bench/bench_accuracy.cpp bench/bench_accuracy_stats.cpp bench/bench_accuracy_stats_report.cpp
            bench/bench_render.cpp bench/bench_calibration.cpp)
target_link_libraries(vb_bench PUBLIC vb_pipeline PRIVATE vb_synthetic vb_viewer vb_io PkgConfig::HTTPLIB
                      Threads::Threads)

# `vibrobed serve`: the viewer over a run folder or a live run.
add_library(vb_serve STATIC serve/serve.cpp serve/serve_live.cpp)
target_link_libraries(vb_serve PUBLIC vb_pipeline vb_viewer PRIVATE vb_io Threads::Threads)

# The command line: registration and the commands' entry points.
add_executable(vibrobed app/main.cpp app/cli_commands.cpp app/render_cli.cpp app/plan_commands.cpp app/stats_commands.cpp app/claims_cli.cpp
               app/render.cpp app/render_movie.cpp app/render_sweep.cpp app/compare.cpp app/export_cli.cpp)
target_link_libraries(vibrobed PRIVATE vb_pipeline vb_bench vb_serve vb_viewer vb_render vb_io vb_scene vb_mpi
                      vb_core CLI11::CLI11)

# The two that include core/version.hpp see the commit being built, not the one configured.
add_dependencies(vb_pipeline vb_version)
add_dependencies(vibrobed vb_version)
