# The fuzz targets (issues 14 and 27): the scene loader, the viewer's HTTP input checks, the raw HTTP heads the
# viewer's connection gate checks, the PNG reader and a run folder's files through their readers, built with
# clang's libFuzzer and AddressSanitizer + UndefinedBehaviorSanitizer (the project's sanitizer build). A project
# of its own so the main build stays GCC: scripts/fuzz configures it into build/fuzz and runs each target for a
# bounded time over tests/fuzz/corpus/<target>.
cmake_minimum_required(VERSION 3.20)
project(vibrobed_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang++ (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++")
endif()
set(VB_SAN address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${VB_SAN} -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                    -O1 -g -ffp-contract=off)
add_link_options(-fsanitize=fuzzer,${VB_SAN})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)

set(SRC ${CMAKE_CURRENT_SOURCE_DIR}/../../src)
add_library(fz_core STATIC ${SRC}/core/rng.cpp ${SRC}/core/hash.cpp ${SRC}/core/files.cpp ${SRC}/core/field_names.cpp
            ${SRC}/core/quantities.cpp)
target_include_directories(fz_core PUBLIC ${SRC})
target_link_libraries(fz_core PUBLIC Eigen3::Eigen)

add_library(fz_scene STATIC ${SRC}/scene/scene_def.cpp ${SRC}/scene/keys.cpp ${SRC}/scene/load.cpp
            ${SRC}/scene/physics.cpp ${SRC}/scene/outputs.cpp ${SRC}/dem/params.cpp ${SRC}/dem/bed.cpp)
target_link_libraries(fz_scene PUBLIC fz_core tomlplusplus::tomlplusplus)

add_library(fz_png STATIC ${SRC}/io/png.cpp ${SRC}/io/atomic_file.cpp)
target_link_libraries(fz_png PUBLIC fz_core PkgConfig::PNG)

add_library(fz_http STATIC ${SRC}/viewer/input.cpp ${SRC}/viewer/request_check.cpp)
target_link_libraries(fz_http PUBLIC fz_core nlohmann_json::nlohmann_json)

add_library(fz_head STATIC ${SRC}/viewer/request_check.cpp)
target_include_directories(fz_head PUBLIC ${SRC})
target_link_libraries(fz_head PUBLIC nlohmann_json::nlohmann_json)

add_library(fz_runfolder STATIC ${SRC}/io/npy.cpp ${SRC}/io/atomic_file.cpp ${SRC}/io/run_lock.cpp)
target_link_libraries(fz_runfolder PUBLIC fz_core nlohmann_json::nlohmann_json)

add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE fz_scene)
add_executable(fuzz_png fuzz_png.cpp)
target_link_libraries(fuzz_png PRIVATE fz_png)
add_executable(fuzz_http fuzz_http.cpp)
target_link_libraries(fuzz_http PRIVATE fz_http)
add_executable(fuzz_head fuzz_head.cpp)
target_link_libraries(fuzz_head PRIVATE fz_head)
add_executable(fuzz_runfolder fuzz_runfolder.cpp)
target_link_libraries(fuzz_runfolder PRIVATE fz_runfolder)
