#pragma once
// Synthetic analysed runs for the claims' tests (test_claims.cpp, test_claims_rules.cpp): the physics of one
// of the paper's systems on a metadata field, and the series, tables and band the rules read.
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "stats/claims.hpp"

namespace vb::test {

constexpr double kD = 0.006;      // m, intruder diameter
constexpr double kPixel = 0.002;  // m
constexpr double kPeriod = 1.0 / 30;

inline std::map<std::string, double> physics(int intruders, double e, double gamma, double layers) {
  return {{"restitution_host_host", 0.9},
          {"restitution_host_intruder", e},
          {"restitution_intruder_intruder", e},
          {"restitution_host_floor", 0.9},
          {"restitution_intruder_floor", 0.9},
          {"gamma", gamma},
          {"frequency_hz", 30},
          {"layers", layers},
          {"hosts", layers * 100},
          {"width_m", 0.2},
          {"intruders", static_cast<double>(intruders)},
          {"host_diameter_m", 0.002},
          {"intruder_diameter_m", kD},
          {"period_s", kPeriod},
          {"slices", 20}};
}

using Entry = std::pair<double, double>;  // value, error

// A run of synthetic fields: the physics on a metadata field, `seconds` long.
struct Synth {
  stats::ClaimRun run;
  Synth(const std::string& dir, int intruders, double e, double gamma = 3.6, double layers = 10,
        double seconds = 100) {
    run.dir = dir;
    Field meta{
        "meta", "", "", {Axis{"i", "", {0}, ""}}, {0}, {0}, 0, 0, physics(intruders, e, gamma, layers)};
    run.fields.push_back(meta);
    run.scalars["cycles"] = {"cycles", "", seconds / kPeriod, 0, 0, 0};
  }
  Synth& scalar(const std::string& name, double v, double e) {
    run.scalars[name] = {name, "", v, e, 0, 0};
    return *this;
  }
  Synth& series(const std::string& name, int n, const std::function<Entry(int)>& f) {
    Field s{name, name, "intruder weights", {Axis{"bin", "", {}, ""}}, {}, {}, 0, 0, {}};
    for (int i = 0; i < n; ++i) {
      s.axes[0].coords.push_back(i);
      const auto [v, e] = f(i);
      s.value.push_back(v);
      s.error.push_back(e);
    }
    run.fields.push_back(s);
    return *this;
  }
  // A [bin, slice] table (8 bins × 20 windows) from f(bin, k); the windows' mean phase k + offset.
  Synth& table(const std::string& name, const std::function<Entry(int, int)>& f, double offset = -0.5) {
    Field t{name, name, "intruder weights", {Axis{"bin", "", {}, ""}, Axis{"slice", "", {}, ""}}, {}, {}, 0,
            0,    {}};
    for (int b = 0; b < 8; ++b) t.axes[0].coords.push_back(b);
    for (int k = 0; k < 20; ++k) t.axes[1].coords.push_back(k);
    for (int b = 0; b < 8; ++b)
      for (int k = 0; k < 20; ++k) {
        const auto [v, e] = f(b, k);
        t.value.push_back(v);
        t.error.push_back(e);
      }
    t.attrs["window_phase_offset_slices"] = offset;
    run.fields.push_back(t);
    return *this;
  }
  // The band through the intruder's rows: dband1_rel [slice, x] from f(x, k) and dband1_rel_mean [x] from
  // f(x, −1), x the pixel centres relative to the intruder (−W/2 … W/2 − px, the paper's 200 mm bed).
  Synth& band(const std::function<Entry(double, int)>& f) {
    Axis x{"x", "m", {}, ""};
    for (int i = 0; i < 100; ++i) x.coords.push_back((i - 50) * kPixel);
    Field rel{"dband1_rel", "", "", {Axis{"slice", "", {}, ""}, x}, {}, {}, 0, 0, {{"pixel_m", kPixel}}};
    Field mean{"dband1_rel_mean", "", "", {x}, {}, {}, 0, 0, {{"pixel_m", kPixel}}};
    for (int k = 0; k < 20; ++k) {
      rel.axes[0].coords.push_back(k);
      for (double xi : x.coords) {
        const auto [v, e] = f(xi, k);
        rel.value.push_back(v);
        rel.error.push_back(e);
      }
    }
    for (double xi : x.coords) {
      const auto [v, e] = f(xi, -1);
      mean.value.push_back(v);
      mean.error.push_back(e);
    }
    run.fields.push_back(rel);
    run.fields.push_back(mean);
    return *this;
  }
};

// The MD force of a phase: c + A cos(φ − θ) at the windows' mean phases (k − ½).
inline auto harmonic(double c, double a, double theta, double e) {
  return [=](int, int k) {
    const double phi = 2 * std::numbers::pi * (k - 0.5) / 20;
    return Entry{c + a * std::cos(phi - theta), e};
  };
}
}  // namespace vb::test
