#pragma once
// Paths the render tests use, set by tests/CMakeLists.txt: VB_SOURCE_DIR (the repository), VB_GOLDEN_DIR
// (tests/golden), VB_OUTPUT_DIR (actual/expected/diff images and scratch files in the build tree), VB_BINARY.
#ifndef VB_OUTPUT_DIR
#error "VB_OUTPUT_DIR must be defined by the build"
#endif
