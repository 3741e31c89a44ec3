#pragma once
// The reader of the output sections (scene/load.cpp only: it is the one place that parses TOML).
#include <toml++/toml.h>

#include "scene/outputs.hpp"

namespace vb::scene {

// Reads one [[figure]] / [[movie]] / [[export]] array into `o`; throws vb::Error naming the key and value
// (with the nearest valid key for a misspelling).

// A TOML value written on the command line, as its holder table {v = VALUE} (scene/load.cpp).
toml::table parse_value(const std::string& value, const std::string& label);

void read_output_section(Outputs& o, const std::string& section, const toml::node& n,
                         const std::string& source);

}  // namespace vb::scene
