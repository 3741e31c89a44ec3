#include "scene/keys.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"
#include "dem/sizes.hpp"

namespace vb::scene {
namespace {

using keys::bad;
using keys::read_integer;
using keys::read_number;
using keys::read_ranged;

KeySpec number(std::string sec, std::string key, double SceneDef::*m, double lo, double hi, bool lo_open,
               std::string unit, std::string doc, bool physics = true) {
  return keys::number(sec, key, m, lo, hi, lo_open, unit, doc, physics);
}
KeySpec opt_number(std::string sec, std::string key, std::optional<double> SceneDef::*m, double lo, double hi,
                   bool lo_open, std::string unit, std::string doc, bool physics = true) {
  return keys::opt_number(sec, key, m, lo, hi, lo_open, unit, doc, physics);
}
template <class I>
KeySpec integer(std::string sec, std::string key, I SceneDef::*m, std::int64_t lo, std::int64_t hi,
                std::string unit, std::string doc, bool physics = true) {
  return keys::integer(sec, key, m, lo, hi, unit, doc, physics);
}
KeySpec boolean(std::string sec, std::string key, bool SceneDef::*m, std::string doc, bool physics = true) {
  return keys::boolean(sec, key, m, doc, physics);
}

// contact.friction and what goes with it. Written only when some pair type has friction, so a frictionless
// scene's resolved file and physics hash are what they were before friction existed.
void add_friction_keys(std::vector<KeySpec>& t) {
  KeySpec mu{"contact",
             "friction",
             "",
             "0 … 10",
             "Coulomb friction μ of every pair type and the floor (0: frictionless, the disks do not rotate; "
             "docs/PHYSICS.md §2b)",
             {},
             {},
             true};
  mu.read = [](SceneDef& s, const toml::node& n, const std::string& w) {
    s.friction = keys::read_ranged(n, w, 0, 10, false);
  };
  mu.write = [](const SceneDef& s, toml::table& tb) {
    if (s.has_friction()) tb.insert("friction", s.friction);
  };
  t.push_back(mu);
  for (int p = 0; p < 5; ++p) {
    const std::string name = kPairNames[p];
    KeySpec f{"contact",
              "friction_" + name,
              "",
              "0 … 10",
              "μ of " + name + " contacts (overrides contact.friction)",
              {},
              {},
              true};
    f.read = [p](SceneDef& s, const toml::node& n, const std::string& w) {
      s.pair_friction[p] = keys::read_ranged(n, w, 0, 10, false);
    };
    f.write = [p, name](const SceneDef& s, toml::table& tb) {
      if (s.has_friction()) tb.insert("friction_" + name, s.friction_of(static_cast<PairType>(p)));
    };
    t.push_back(f);
  }
  auto ratio = [&](const std::string& key, double SceneDef::*m, double lo, bool lo_open,
                   const std::string& doc) {
    KeySpec k{"contact", key, "", keys::range_text(lo, 10, lo_open), doc, {}, {}, true};
    k.read = [=](SceneDef& s, const toml::node& n, const std::string& w) {
      s.*m = keys::read_ranged(n, w, lo, 10, lo_open);
    };
    k.write = [=](const SceneDef& s, toml::table& tb) {
      if (s.has_friction()) tb.insert(key, s.*m);
    };
    t.push_back(k);
  };
  ratio("tangential_stiffness_ratio", &SceneDef::tangential_stiffness_ratio, 0, true,
        "k_t / k of the tangential spring (1/3: the tangential oscillation of disks has the normal one's "
        "period)");
  ratio("tangential_damping_ratio", &SceneDef::tangential_damping_ratio, 0, false,
        "γ_t / γ of each pair type (1/3: the normal damping ratio, so a sticking impact's tangential "
        "restitution is e)");
}

std::vector<KeySpec> build_table() {
  std::vector<KeySpec> t;
  t.push_back(
      integer("bed", "hosts", &SceneDef::hosts, 0, 2000000, "", "number of host disks (generated bed)"));
  t.push_back(
      number("bed", "host_diameter", &SceneDef::host_diameter, 0, 1, true, "m", "host disk diameter d"));
  t.push_back(number("bed", "host_mass", &SceneDef::host_mass, 0, 1e3, true, "kg", "host disk mass m"));
  t.push_back(number("bed", "width", &SceneDef::width, 0, 1e3, true, "m", "bed width W (periodic in x)"));

  t.push_back(integer("intruders", "count", &SceneDef::intruders, 0, 100000, "", "number of intruder disks"));
  t.push_back(
      number("intruders", "diameter", &SceneDef::intruder_diameter, 0, 10, true, "m", "intruder diameter D"));
  t.push_back(opt_number("intruders", "mass", &SceneDef::intruder_mass, 0, 1e6, true, "kg",
                         "intruder mass (default: equal areal density, m (D/d)²)"));
  {
    KeySpec k{
        "intruders", "positions", "m", "list of [x, z]", "initial intruder positions (others are placed)",
        {},          {},          true};
    k.read = [](SceneDef& s, const toml::node& n, const std::string& w) {
      const toml::array* a = n.as_array();
      if (!a) bad(w, "must be an array of [x, z] pairs");
      s.intruder_positions.clear();
      for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::array* p = (*a)[i].as_array();
        const std::string wi = w + "[" + std::to_string(i) + "]";
        if (!p || p->size() != 2) bad(wi, "must be a pair [x, z] in m");
        s.intruder_positions.emplace_back(read_ranged((*p)[0], wi, -1e3, 1e3, false),
                                          read_ranged((*p)[1], wi, -1e3, 1e3, false));
      }
    };
    k.write = [](const SceneDef& s, toml::table& tb) {
      if (s.intruder_positions.empty()) return;
      toml::array a;
      for (const auto& p : s.intruder_positions) a.push_back(toml::array{p.x(), p.y()});
      tb.insert("positions", a);
    };
    t.push_back(k);
  }
  t.push_back(opt_number("intruders", "held_separation", &SceneDef::held_separation, 0, 1e3, true, "m",
                         "hold the two intruders this far apart horizontally, their pair free to move "
                         "(docs/PHYSICS.md, held pairs)"));

  t.push_back(number("contact", "stiffness", &SceneDef::stiffness, 0, 1e12, true, "N/m",
                     "spring constant k of every contact"));
  t.push_back(number("contact", "restitution", &SceneDef::restitution, 0, 1, true, "",
                     "coefficient of restitution e of every pair type (γ derived per pair type)"));
  for (int p = 0; p < 5; ++p) {
    const std::string name = kPairNames[p];
    KeySpec e{"contact",
              "restitution_" + name,
              "",
              "> 0 … 1",
              "restitution of " + name + " contacts (overrides contact.restitution)",
              {},
              {},
              true};
    e.read = [p](SceneDef& s, const toml::node& n, const std::string& w) {
      s.pair_restitution[p] = read_ranged(n, w, 0, 1, true);
    };
    e.write = [p, name](const SceneDef& s, toml::table& tb) {
      tb.insert("restitution_" + name, s.restitution_of(static_cast<PairType>(p)));
    };
    t.push_back(e);
    KeySpec g{"contact",
              "damping_" + name,
              "kg/s",
              "≥ 0",
              "dashpot γ of " + name + " contacts (overrides the e-derived value)",
              {},
              {},
              true};
    g.read = [p](SceneDef& s, const toml::node& n, const std::string& w) {
      s.pair_damping[p] = read_ranged(n, w, 0, 1e12, false);
    };
    g.write = [p, name](const SceneDef& s, toml::table& tb) {
      if (s.pair_damping[p]) tb.insert("damping_" + name, *s.pair_damping[p]);
    };
    t.push_back(g);
  }
  t.push_back(boolean("contact", "clip_tensile", &SceneDef::clip_tensile,
                      "clip the normal force at zero (changes e: the closed form assumes unclipped)"));
  add_friction_keys(t);

  t.push_back(boolean("drive", "enabled", &SceneDef::drive, "vibrate the floor"));
  t.push_back(number("drive", "frequency", &SceneDef::frequency, 0, 1e5, true, "Hz",
                     "vibration frequency f (also the sampling clock)"));
  t.push_back(number("drive", "gamma", &SceneDef::gamma, 0, 1000, false, "", "Γ = A ω² / g"));
  t.push_back(opt_number("drive", "amplitude", &SceneDef::amplitude, 0, 1, false, "m",
                         "floor amplitude A (overrides Γ)"));
  t.push_back(number("drive", "gravity", &SceneDef::gravity, 0, 1e4, false, "m/s²",
                     "gravitational acceleration (0 switches it off)"));

  t.push_back(integer("run", "cycles", &SceneDef::cycles, 0, kMaxCycles, "",
                      "driven cycles measured after settling", false));
  t.push_back(opt_number("run", "seconds", &SceneDef::seconds, 0, kMaxRunSeconds, false, "s",
                         "measured simulated time (alternative to cycles)", false));
  t.push_back(number("run", "settle_seconds", &SceneDef::settle_seconds, 0, 1e6, false, "s",
                     "undriven settling under gravity before the drive starts"));
  t.push_back(integer("run", "settle_cycles", &SceneDef::settle_cycles, 0, kMaxCycles, "",
                      "driven cycles run before any measurement"));
  t.push_back(
      number("run", "tc_over_dt", &SceneDef::tc_over_dt, 0, 1e6, true, "", "N: dt ≤ t_c(shortest pair) / N"));
  t.push_back(opt_number("run", "dt", &SceneDef::dt, 0, 1, true, "s",
                         "time step upper bound (overrides tc_over_dt)"));
  {
    KeySpec k{"run",
              "integrator",
              "",
              "velocity_verlet | gear5",
              "time integrator (velocity Verlet; gear5: Gear's fifth-order predictor–corrector)",
              {},
              {},
              true};
    k.read = [](SceneDef& s, const toml::node& n, const std::string& w) {
      auto v = n.value_exact<std::string>();
      if (!v || (*v != "velocity_verlet" && *v != "gear5"))
        bad(w, "must be \"velocity_verlet\" or \"gear5\"");
      s.integrator = *v;
    };
    k.write = [](const SceneDef& s, toml::table& t) { t.insert("integrator", s.integrator); };
    t.push_back(k);
  }
  t.push_back(integer("run", "seed", &SceneDef::seed, 0, std::int64_t{1} << 62, "",
                      "random seed of the generated bed"));
  {
    // Written as the value in effect, so that the physics hash and a resolved scene name the skin that ran.
    KeySpec k = opt_number("run", "skin", &SceneDef::skin, 0, 10, true, "d",
                           "Verlet skin in host diameters (default " + format_shortest(SceneDef::kSkin) +
                               "; " + format_shortest(SceneDef::kWideBedSkin) + " in beds of " +
                               std::to_string(dem::kSortedFrom) + " particles or more)");
    k.write = [](const SceneDef& s, toml::table& t) { t.insert("skin", s.skin_value()); };
    t.push_back(k);
  }
  t.push_back(number("run", "max_overlap", &SceneDef::max_overlap, 0, 0.5, true, "",
                     "guard: largest overlap / smaller diameter before the run stops"));
  t.push_back(number("run", "checkpoint_minutes", &SceneDef::checkpoint_minutes, 0, 1e6, true, "min",
                     "wall-clock minutes between checkpoints", false));
  // [stats] changes what is measured, never the trajectory: none of it is physics (the intruder impulse log
  // it may switch on provably leaves the state bit-identical, tests/regression/test_determinism.cpp).
  t.push_back(boolean("stats", "enabled", &SceneDef::stats_enabled,
                      "accumulate the phase-resolved statistics (fields, forces, tracks) while measuring",
                      false));
  t.push_back(KeySpec{
      "stats", "reference", "", "folder",
      "folder of a finished no-intruder run of the same bed supplying n̄₀, K̄₀ (relative to the working "
      "directory; \"\": none)",
      [](SceneDef& s, const toml::node& n, const std::string& w) {
        auto v = n.value_exact<std::string>();
        if (!v) bad(w, "must be a string: the folder of a finished reference run");
        s.stats_reference = *v;
      },
      [](const SceneDef& s, toml::table& tb) { tb.insert("reference", s.stats_reference); }, false});
  t.push_back(integer(
      "stats", "block_cycles", &SceneDef::stats_block_cycles, 1, std::int64_t{1} << 30, "",
      "cycles per block for the block-average standard errors (longer than the correlation time)", false));
  t.push_back(number("stats", "pixel", &SceneDef::stats_pixel, 0, 1, true, "m",
                     "pixel side of the lab-frame grid", false));
  t.push_back(number("stats", "height", &SceneDef::stats_height, 0, 100, true, "m",
                     "grid height above the floor's lowest position (hosts above are counted as overflow)",
                     false));
  t.push_back(number("stats", "max_separation", &SceneDef::stats_max_separation, 0, 1e3, false, "m",
                     "two intruders: separation bins with maps reach this far (0: up to W/2)", false));
  t.push_back(number("stats", "eos_clip", &SceneDef::stats_eos_clip, 0, 0.999, true, "",
                     "the equation of state clips n at this fraction of close packing n_c", false));
  t.push_back(KeySpec{"scene", "name", "", "text", "name of the scene",
                      [](SceneDef& s, const toml::node& n, const std::string& w) {
                        auto v = n.value_exact<std::string>();
                        if (!v) bad(w, "must be a string");
                        check_scene_name(*v, w);
                        s.name = *v;
                      },
                      [](const SceneDef& s, toml::table& tb) { tb.insert("name", s.name); }, false});
  return t;
}

}  // namespace

// A scene name becomes a folder (out/NAME): one path component, no way up or out.
void check_scene_name(const std::string& name, const std::string& where) {
  const bool ok = !name.empty() && name.size() <= 128 && name.front() != '.' && name.front() != '-' &&
                  std::all_of(name.begin(), name.end(), [](char c) {
                    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                           c == '_' || c == '-' || c == '.';
                  });
  if (!ok)
    throw Error(where + " = \"" + name +
                "\" cannot name a run folder (out/NAME): use letters, digits, '_', '-' "
                "and '.' (not first), at most 128 characters, e.g. \"paper_fig3\"");
}

const std::vector<KeySpec>& key_table() {
  static const std::vector<KeySpec> t = build_table();
  return t;
}

const std::vector<std::string>& section_names() {
  static const std::vector<std::string> s = {"scene", "bed",      "intruders", "contact", "drive", "run",
                                             "stats", "particle", "figure",    "movie",   "export"};
  return s;
}

}  // namespace vb::scene
