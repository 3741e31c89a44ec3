#pragma once
// The analysed Fields of one run, looked up by name, with the checks a renderer needs: a map is [slice, z, x]
// with evenly spaced pixel centres, a series is [slice], a force table is [bin, slice].
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/field.hpp"
#include "render/field_layer.hpp"

namespace vb::render {

// How much measurement a run's fields rest on (issue 23 §3: every figure says it): summary.json's
// stats.scalars.cycles, .blocks and .runs and stats.block_cycles, with the drive period from the fields.
struct RunStatistics {
  double cycles = NAN;        // measured drive cycles, every replica together
  double block_cycles = NAN;  // cycles per block
  double period_s = NAN;      // s, one drive cycle
  int blocks = -1;            // independent blocks of the error estimates; −1: not recorded
  int runs = -1;              // replicas merged; −1: not recorded
  bool known() const { return blocks >= 0; }
  double seconds() const { return cycles * period_s; }  // s simulated while measuring
};
// Reads DIR/summary.json; a statistics with blocks −1 where the file or its stats.scalars are missing (older
// outputs, hand-made fields). Throws vb::Error naming the file when it is not JSON. period_s: the fields'.
RunStatistics read_run_statistics(const std::string& dir, double period_s);

class FieldSet {
 public:
  FieldSet() = default;
  FieldSet(std::vector<Field> fields, std::string source);
  // io::read_fields(dir), remembered with the folder for messages and labels, with its summary.json's
  // statistics (read_run_statistics).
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
  // What the figures' footers say about the measurement (not recorded for fields made in memory unless set).
  const RunStatistics& statistics() const { return statistics_; }
  void set_statistics(const RunStatistics& s) { statistics_ = s; }

 private:
  std::vector<Field> fields_;
  std::string source_, label_;
  RunStatistics statistics_;
};

// Checks that f is a map [slice, z, x] with evenly spaced coordinates; throws naming what is wrong.
void require_map(const Field& f);
// One slice of a map as a grid whose edges lie half a pixel beyond the first and last centres.
Grid map_grid(const Field& f, int slice);
// The values of a [slice] series, or of row `bin` of a [bin, slice] table.
std::vector<double> series(const Field& f, std::optional<std::size_t> bin = std::nullopt);
std::vector<double> series_error(const Field& f, std::optional<std::size_t> bin = std::nullopt);

}  // namespace vb::render
