#pragma once
// NPY (format 1.0, little-endian float64, C order) and the fields folder: DIR/fields/NAME.npy,
// DIR/fields/NAME.err.npy and DIR/fields/index.json (name, label, units, shape, axes with coordinates, samples,
// attrs). numpy.load reads every file.
#include <string>
#include <vector>

#include "core/field.hpp"

namespace vb::io {

std::vector<unsigned char> encode_npy(const std::vector<double>& data, const std::vector<std::size_t>& shape);
std::vector<double> decode_npy(const std::vector<unsigned char>& bytes, std::vector<std::size_t>& shape,
                               const std::string& what);

// Writes every field (atomically, file by file, index last).
void write_fields(const std::string& dir, const std::vector<Field>& fields);
// Reads DIR/fields/index.json and the arrays it names; throws vb::Error naming a missing or inconsistent file.
std::vector<Field> read_fields(const std::string& dir);

}  // namespace vb::io
