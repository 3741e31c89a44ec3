#pragma once
// NPY (format 1.0, little-endian float64, C order) and the fields folder: DIR/fields/NAME.npy,
// DIR/fields/NAME.err.npy and DIR/fields/index.json (name, label, units, shape, axes with coordinates and
// origin, samples, attrs). numpy.load reads every file.
#include <string>
#include <vector>

#include "core/field.hpp"

namespace vb::io {

std::vector<unsigned char> encode_npy(const std::vector<double>& data, const std::vector<std::size_t>& shape);
std::vector<double> decode_npy(const std::vector<unsigned char>& bytes, std::vector<std::size_t>& shape,
                               const std::string& what);

// Writes every field (atomically, file by file, index last). index.json is {"format", "version": 2, "about",
// "fields": [...]}; `about_json` (a JSON object's text; "" for none) says what produced the fields and what
// their errors, samples and axes mean.
void write_fields(const std::string& dir, const std::vector<Field>& fields,
                  const std::string& about_json = "");
// Copies the fields `names` (all when empty) of DIR/fields, values and errors, into folder `to` with an
// index.json of exactly those (and the source's "about"). Returns the files written. Throws vb::Error naming
// an unknown field before copying anything.
std::vector<std::string> copy_fields(const std::string& from_dir, const std::string& to,
                                     const std::vector<std::string>& names);
// Reads DIR/fields/index.json and the arrays it names; throws vb::Error naming a missing or inconsistent
// file.
std::vector<Field> read_fields(const std::string& dir);

}  // namespace vb::io
