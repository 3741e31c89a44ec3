#pragma once
// What the rule files share (claims_rules_bed.cpp: Figs 1–4; claims_rules_force.cpp: Fig 5, its inset and the
// e = 0.7 force; claims_rules_text.cpp: clustering, Γ = 6 and the deep bed): the paper's constants, Numbers
// read from fields and scalars, and the early and late windows of the MD force.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "stats/claims.hpp"
#include "stats/claims_measures.hpp"

namespace vb::stats::rules {

inline constexpr int kBin = 3;               // separation 3–4 D
inline constexpr double kFarFieldD = 6.0;    // the far field begins 6 D from the intruder
inline constexpr double kPaperHalo = -0.05;  // "of around 5 %"
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline const ClaimOptions& opts(const ClaimInput& in) {
  static const ClaimOptions defaults;
  return in.options ? *in.options : defaults;
}

inline std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// Value and error of entry i of a field (NaN when missing).
inline Number entry(const Field* f, std::size_t i, const std::string& name) {
  if (!f || i >= f->value.size()) return {name, kNaN, kNaN, ""};
  return {name, f->value[i], f->error.empty() ? kNaN : f->error[i], f->units};
}
inline Number scalar(const ClaimRun& r, const std::string& key, const std::string& name) {
  const Scalar* s = r.scalar(key);
  return s ? Number{name, s->value, s->error, s->unit} : Number{name, kNaN, kNaN, ""};
}
inline Number table(const ClaimRun& r, const std::string& field, int bin, int slice,
                    const std::string& name) {
  const Field* f = r.find(field);
  if (!f || f->axes.size() != 2 || bin >= static_cast<int>(f->axes[0].size())) return {name, kNaN, kNaN, ""};
  return entry(f, f->offset({std::size_t(bin), std::size_t(slice)}), name);
}
inline Number named(Number n, const std::string& name, const std::string& unit = "") {
  n.name = name;
  if (!unit.empty()) n.unit = unit;
  return n;
}
inline Number difference(const Number& a, const Number& b, double wb, const std::string& name) {
  return {name, a.value - wb * b.value, std::hypot(a.error, wb * b.error), a.unit};
}
inline Number scaled(Number n, double by, const std::string& unit) {
  n.value /= by;
  n.error /= by;
  n.unit = unit;
  return n;
}

// "Early" and "late": the MD windows (k−1, k] whose mean phase k − ½ lies in [2, 6) and [6, 10) slices.
inline Number early(const Field& md, int bin = kBin) {
  return named(window_mean(row_of(md, bin), 3, 6), "", md.units);
}
inline Number late(const Field& md, int bin = kBin) {
  return named(window_mean(row_of(md, bin), 7, 10), "", md.units);
}

// Defined in claims_rules_force.cpp, used by the Γ = 6 rules too.
Number curve(const ClaimRun& run, const std::string& name);
void curve_evidence(const ClaimRun& run, const std::string& system, ClaimResult& r);

}  // namespace vb::stats::rules
