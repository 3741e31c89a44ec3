#pragma once
// The analysed Fields of one run, looked up by name, with the checks a renderer needs: a map is [slice, z, x]
// with evenly spaced pixel centres, a series is [slice], a force table is [bin, slice].
#include <optional>
#include <string>
#include <vector>

#include "core/field.hpp"
#include "render/field_layer.hpp"

namespace vb::render {

class FieldSet {
 public:
  FieldSet() = default;
  FieldSet(std::vector<Field> fields, std::string source);
  // io::read_fields(dir), remembered with the folder for messages and labels.
  static FieldSet load(const std::string& dir);

  const Field* find(const std::string& name) const;
  // Throws vb::Error naming the source, what the field is needed for, and the fields that are there.
  const Field& require(const std::string& name, const std::string& purpose) const;
  std::vector<std::string> names() const;
  const std::string& source() const { return source_; }
  // How legends name this run (e.g. "e = 0.7"); empty: run_label() decides.
  const std::string& label() const { return label_; }
  void set_label(std::string l) { label_ = std::move(l); }
  // An attribute from the named field, else from any field; `fallback` when none has it.
  double attr(const std::string& key, double fallback, const Field* first = nullptr) const;
  bool has_attr(const std::string& key) const;

 private:
  std::vector<Field> fields_;
  std::string source_, label_;
};

// Checks that f is a map [slice, z, x] with evenly spaced coordinates; throws naming what is wrong.
void require_map(const Field& f);
// One slice of a map as a grid whose edges lie half a pixel beyond the first and last centres.
Grid map_grid(const Field& f, int slice);
// The values of a [slice] series, or of row `bin` of a [bin, slice] table.
std::vector<double> series(const Field& f, std::optional<std::size_t> bin = std::nullopt);
std::vector<double> series_error(const Field& f, std::optional<std::size_t> bin = std::nullopt);

}  // namespace vb::render
