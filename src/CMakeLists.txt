# One library per module; links are PRIVATE except where a module's headers expose another module's types
# (DESIGN.md §2: dem sees only core; scene sees core and dem definitions; only app wires modules together).

add_library(vb_core STATIC core/rng.cpp core/hash.cpp)
target_include_directories(vb_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vb_core PUBLIC Eigen3::Eigen)

add_library(vb_dem STATIC dem/params.cpp dem/neighbor.cpp dem/world.cpp dem/bed.cpp dem/gear.cpp)
target_link_libraries(vb_dem PUBLIC vb_core)

add_library(vb_scene STATIC scene/scene_def.cpp scene/keys.cpp scene/load.cpp scene/physics.cpp)
target_link_libraries(vb_scene PUBLIC vb_core PRIVATE vb_dem tomlplusplus::tomlplusplus)
# scene/physics.hpp returns dem definitions (header-only structs)
target_include_directories(vb_scene INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_library(vb_io STATIC io/atomic_file.cpp io/checkpoint.cpp io/npy.cpp)
target_link_libraries(vb_io PUBLIC vb_core PRIVATE nlohmann_json::nlohmann_json)

add_library(vb_app STATIC app/runner.cpp app/check.cpp app/bench.cpp)
target_link_libraries(vb_app PUBLIC vb_core PRIVATE vb_dem vb_scene vb_io nlohmann_json::nlohmann_json)

add_executable(vibrobed app/main.cpp)
target_link_libraries(vibrobed PRIVATE vb_app vb_scene vb_core CLI11::CLI11)
