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

// Writes every field as one unit: the arrays and index.json go into a staging folder DIR/fields.tmp.PID that
// replaces DIR/fields in one rename (renameat2 RENAME_EXCHANGE; the old set is then removed), so a writer
// stopped at any point leaves the old set or the new one. index.json is {"format", "version": 2, "about",
// "fields": [...]}; `about_json` (a JSON object's text; "" for none) says what produced the fields and what
// their errors, samples and axes mean. An "about" with "fields_hash" pairs the fields with DIR/summary.json
// (its "stats"."fields_hash"): readers refuse a pair that disagrees.
void write_fields(const std::string& dir, const std::vector<Field>& fields,
                  const std::string& about_json = "");
// Copies the fields `names` (all when empty) of DIR/fields, values and errors, into folder `to` with an
// index.json of exactly those (and the source's "about"). Returns the files written. Throws vb::Error naming
// an unknown field before copying anything.
std::vector<std::string> copy_fields(const std::string& from_dir, const std::string& to,
                                     const std::vector<std::string>& names);
// Reads DIR/fields/index.json and the arrays it names; throws vb::Error naming a missing or inconsistent
// file, and when index.json names its analysis ("about"."fields_hash"), a DIR/summary.json that is missing or
// names another (a writer stopped between the two), with the repair (vibrobed analyze DIR). copy_fields
// checks the same.
std::vector<Field> read_fields(const std::string& dir);
// The names DIR/fields/index.json lists (none when it is missing or unreadable); no array is read.
std::vector<std::string> indexed_field_names(const std::string& dir);

}  // namespace vb::io
