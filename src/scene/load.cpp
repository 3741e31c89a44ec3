#include "scene/load.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/format.hpp"
#include "core/hash.hpp"
#include "scene/keys.hpp"
#include "scene/outputs_read.hpp"

namespace vb::scene {

namespace {

std::string line_of(const toml::node& n) {
  const auto& src = n.source();
  return src.begin.line ? " (line " + std::to_string(src.begin.line) + ")" : "";
}

void read_particles(SceneDef& s, const toml::node& n, const std::string& source) {
  const toml::array* a = n.as_array();
  if (!a || !a->is_array_of_tables())
    throw Error(source + ": particle must be written as [[particle]] tables");
  static const std::vector<std::string> particle_keys = {"species", "x", "z", "vx", "vz", "omega"};
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table& t = *(*a)[i].as_table();
    const std::string where = source + ": particle[" + std::to_string(i) + "]" + line_of((*a)[i]);
    ParticleSpec p;
    bool has_x = false, has_z = false;
    for (auto&& entry : t) {
      // Not a structured binding: the lambda below captures the value (clang before 16 cannot capture
      // bindings).
      const std::string key(entry.first.str());
      const toml::node& v = entry.second;
      // m and m/s within ±1000; ω (rad/s) within ±10⁶, a rim speed of 1000 m/s on the paper's host.
      auto num = [&](double& out, double bound = 1e3) {
        auto d = v.value<double>();
        if (!d || !v.is_number()) throw Error(where + "." + key + " must be a number");
        if (!std::isfinite(*d) || std::fabs(*d) > bound)
          throw Error(where + "." + key + " = " + format_shortest(*d) + " is out of range: allowed −" +
                      format_shortest(bound) + " … " + format_shortest(bound));
        out = *d;
      };
      if (key == "species") {
        auto sp = v.value_exact<std::string>();
        if (!sp || (*sp != "host" && *sp != "intruder"))
          throw Error(where + ".species must be \"host\" or \"intruder\"");
        p.species = *sp;
      } else if (key == "x") {
        num(p.x), has_x = true;
      } else if (key == "z") {
        num(p.z), has_z = true;
      } else if (key == "vx") {
        num(p.vx);
      } else if (key == "vz") {
        num(p.vz);
      } else if (key == "omega") {
        num(p.omega, 1e6);
      } else {
        const std::string near = keys::nearest(key, particle_keys);
        throw Error(where + ": unknown key '" + key + "'" +
                    (near.empty() ? "" : "; did you mean '" + near + "'?") +
                    " Allowed: species, x, z, vx, vz, omega");
      }
    }
    if (!has_x || !has_z) throw Error(where + " needs both x and z (m)");
    s.particles.push_back(p);
  }
}

// Applies `--set section.key=value` to the parsed scene; returns "section.key".
std::string apply_override(toml::table& root, const std::string& assignment) {
  const std::string label = "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(label + ": expected section.key=value, e.g. --set contact.restitution=0.7");
  std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  const auto dot = key.find('.');
  if (dot == std::string::npos) throw Error(label + ": the key needs its section, e.g. run.cycles");
  const std::string sec = key.substr(0, dot), name = key.substr(dot + 1);
  const toml::table holder = parse_value(value, label);
  if (!root.contains(sec)) root.insert(sec, toml::table{});
  toml::table* st = root[sec].as_table();
  if (!st) throw Error(label + ": [" + sec + "] is not a table");
  st->insert_or_assign(name, *holder.get("v"));
  return key;
}

// Measured cycles of `seconds` of drive, within run.cycles' range.
std::int64_t cycles_of_seconds(double seconds, double frequency, const std::string& where) {
  const double cycles = std::round(seconds * frequency);
  if (!(cycles >= 0 && cycles <= static_cast<double>(kMaxCycles)))
    throw Error(where + " = " + format_number(seconds, 6) + " s is " + format_number(cycles, 6) +
                " cycles at drive.frequency = " + format_number(frequency, 6) +
                " Hz, more than run.cycles allows (" + std::to_string(kMaxCycles) + "); give fewer seconds");
  // A time asked for that rounds to no cycle would give a "complete" run of no samples.
  if (cycles == 0 && seconds > 0)
    throw Error(where + " = " + format_number(seconds, 6) + " s is " + format_number(seconds * frequency, 3) +
                " drive cycles of period T = " + format_number(1 / frequency, 6) +
                " s (drive.frequency = " + format_number(frequency, 6) +
                " Hz), which rounds to 0: nothing would be measured; give at least " +
                format_number(0.5 / frequency, 6) + " s (T/2 rounds to one cycle), e.g. " +
                format_number(1 / frequency, 6) + " s for one cycle");
  return static_cast<std::int64_t>(cycles);
}

// intruders.held_separation: two generated intruders, far enough apart never to touch side by side and within
// half the bed (the separation is a minimum image); given positions must lie that far apart.
void validate_held(const SceneDef& s, const std::string& src,
                   const std::map<std::string, std::string>& label) {
  if (!s.held_separation) return;
  const double sep = *s.held_separation, d = s.intruder_diameter;
  const std::string where =
      (label.count("intruders.held_separation") ? label.at("intruders.held_separation") : src) +
      ": intruders.held_separation = " + format_number(sep, 6) + " m";
  if (s.explicit_particles() || s.intruders != 2)
    throw Error(where + " holds a pair: it needs intruders.count = 2 (and no [[particle]] list), not " +
                std::to_string(s.explicit_particles() ? 0 : s.intruders) + " intruders");
  if (!(sep > d * (1 + 1e-9)))
    throw Error(where + " is not more than the intruder diameter D = " + format_number(d, 6) +
                " m: the held intruders would overlap; give at least " + format_number(1.25 * d, 6) + " m");
  if (!(sep <= 0.5 * s.width))
    throw Error(where + " is more than half of bed.width = " + format_number(s.width, 6) +
                " m: the separation is measured across the nearer side of the periodic bed; give at most " +
                format_number(0.5 * s.width, 6) + " m or widen the bed");
  if (s.intruder_positions.size() == 2) {
    double dx = std::fabs(s.intruder_positions[1].x() - s.intruder_positions[0].x());
    dx = std::min(dx, s.width - dx);
    if (std::fabs(dx - sep) > 1e-9 * std::max(1.0, sep))
      throw Error(where + " but intruders.positions are " + format_number(dx, 6) +
                  " m apart: remove intruders.positions (the pair is then placed about the bed's middle) or "
                  "place them held_separation apart");
  } else if (!s.intruder_positions.empty()) {
    throw Error(where +
                ": give both intruders.positions or none (the pair is then placed about the bed's "
                "middle)");
  }
}

// `label`: the --set that gave a key (errors about it name that, not the file).
void validate(const SceneDef& s, const std::string& src, const toml::table& root,
              const std::map<std::string, std::string>& label) {
  auto given = [&](const char* sec, const char* key) { return root[sec][key].node() != nullptr; };
  if (s.explicit_particles()) {
    if (given("bed", "hosts") || given("intruders", "count"))
      throw Error(src +
                  ": bed.hosts / intruders.count cannot be combined with a [[particle]] list "
                  "(the list defines the particles); remove one of them");
  } else {
    if (static_cast<int>(s.intruder_positions.size()) > s.intruders)
      throw Error(src + ": intruders.positions lists " + std::to_string(s.intruder_positions.size()) +
                  " positions but intruders.count is " + std::to_string(s.intruders));
    // Inside the periodic bed and above the floor's lowest position −A by at least the intruder's radius.
    const double floor_z = -s.amplitude_value();
    for (std::size_t i = 0; i < s.intruder_positions.size(); ++i) {
      const double x = s.intruder_positions[i].x(), z = s.intruder_positions[i].y();
      const double z_min = floor_z + 0.5 * s.intruder_diameter;
      if (!(x >= 0 && x < s.width) || !(z >= z_min))
        throw Error((label.count("intruders.positions") ? label.at("intruders.positions") : src) +
                    ": intruders.positions[" + std::to_string(i) + "] = [" + format_number(x, 6) + ", " +
                    format_number(z, 6) + "] m lies outside the bed: x must be in [0, bed.width = " +
                    format_number(s.width, 6) + ") and z at least " + format_number(z_min, 6) +
                    " (the floor's lowest position plus the intruder's radius)");
    }
  }
  validate_held(s, src, label);
  if (s.host_count() + s.intruder_count() == 0)
    throw Error(src + ": the scene has no particles: set bed.hosts or give a [[particle]] list");
  if (s.width < 3 * std::max(s.host_diameter, s.intruders ? s.intruder_diameter : 0.0) &&
      !s.explicit_particles())
    throw Error(src + ": bed.width must be at least three particle diameters");
  if (given("drive", "gamma") && given("drive", "amplitude"))
    throw Error(src + ": give drive.gamma or drive.amplitude, not both");
  if (s.drive && s.gravity == 0 && !s.amplitude)
    throw Error(src + ": with drive.gravity = 0, Γ does not define an amplitude: set drive.amplitude (m)");
  // The amplitude Γ gives is written into the resolved scene as drive.amplitude: it must be one that key
  // takes (0 … 1 m), or the run's own scene.toml would not load again.
  if (s.drive && !s.amplitude && !(s.amplitude_value() <= 1))
    throw Error(src + ": drive.gamma = " + format_number(s.gamma, 6) +
                " at drive.frequency = " + format_number(s.frequency, 6) + " Hz is a floor amplitude of " +
                format_number(s.amplitude_value(), 4) +
                " m, beyond drive.amplitude's range (0 … 1 m): raise drive.frequency or lower drive.gamma");
  if (given("run", "cycles") && given("run", "seconds"))
    throw Error(src + ": give run.cycles or run.seconds, not both");
  if (s.intruder_count() > 0 && s.intruder_diameter < s.host_diameter && !s.explicit_particles())
    throw Error(src + ": intruders.diameter must not be smaller than bed.host_diameter");
}

// No string of a scene holds a control character: a NUL would cut a file or folder name short where it
// reaches the system, and no key has a use for the others. `path` names the key as errors do
// (figure[0].file).
void check_strings(const toml::node& n, const std::string& path, const std::string& source,
                   const std::map<std::string, std::string>& label) {
  if (const auto* v = n.as_string()) {
    for (const char c : v->get())
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
        const auto given = label.find(path);
        throw Error((given != label.end() ? given->second : source) + ": " + path + line_of(n) +
                    " holds a control character (byte " + std::to_string(static_cast<unsigned char>(c)) +
                    "): write it without one");
      }
  } else if (const auto* t = n.as_table()) {
    for (auto&& [k, v] : *t)
      check_strings(v, (path.empty() ? "" : path + ".") + std::string(k.str()), source, label);
  } else if (const auto* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i)
      check_strings((*a)[i], path + "[" + std::to_string(i) + "]", source, label);
  }
}

SceneDef from_table(toml::table& root, const std::string& source, const std::vector<std::string>& overrides) {
  // Errors about an overridden key name the --set that gave it, not the file.
  std::map<std::string, std::string> label;
  for (const auto& o : overrides) label[apply_override(root, o)] = "--set " + o;
  check_strings(root, "", source, label);
  SceneDef s;
  const auto& table = key_table();
  const auto& sections = section_names();
  // Explicit particle lists default to no settling: a collision scene starts exactly as written.
  if (root.contains("particle")) {
    s.settle_seconds = 0;
    s.settle_cycles = 0;
  }
  for (auto&& [sk, sv] : root) {
    const std::string sec(sk.str());
    if (!sv.is_table() && !sv.is_array()) {
      // A key before any [section] header: name the section(s) that have it.
      std::string home;
      for (const auto& k : key_table())
        if (k.key == sec) home += (home.empty() ? "[" : " or [") + k.section + "]";
      throw Error(source + ": " + sec + " = " + keys::toml_text(sv) + line_of(sv) +
                  " stands before any section header" +
                  (home.empty() ? "; every key belongs to a section (vibrobed keys lists them)"
                                : ": put it under " + home + " (e.g. a line [" +
                                      home.substr(1, home.find(']') - 1) + "] above it)"));
    }
    if (std::find(sections.begin(), sections.end(), sec) == sections.end()) {
      const std::string near = keys::nearest(sec, sections);
      throw Error(source + ": unknown section [" + sec + "]" + line_of(sv) +
                  (near.empty() ? "" : "; did you mean [" + near + "]?"));
    }
    if (sec == "particle") {
      read_particles(s, sv, source);
      continue;
    }
    if (const auto& outs = output_sections(); std::find(outs.begin(), outs.end(), sec) != outs.end()) {
      read_output_section(s.outputs, sec, sv, source);
      continue;
    }
    const toml::table* st = sv.as_table();
    if (!st) throw Error(source + ": " + sec + " must be a section [" + sec + "]");
    keys::read_table(
        s, *st, table, sec,
        [&](const std::string& key, const toml::node& kv) {
          const auto given = label.find(sec + "." + key);
          return given != label.end() ? given->second + ": " + sec + "." + key
                                      : source + ": " + sec + "." + key + line_of(kv);
        },
        [&](const std::string& key, const toml::node& kv, const std::string& near) {
          return source + ": unknown key " + sec + "." + key + line_of(kv) +
                 (near.empty() ? "" : "; did you mean " + sec + "." + near + "?");
        });
  }
  validate(s, source, root, label);
  if (s.seconds) {
    const auto given = label.find("run.seconds");
    s.cycles =
        cycles_of_seconds(*s.seconds, s.frequency,
                          given != label.end() ? given->second + ": run.seconds" : source + ": run.seconds");
    s.seconds.reset();
  }
  return s;
}

}  // namespace

// A TOML value written on the command line ("0.7", "true", "[[0.1, 0.02]]"; a bare word is a string).
// Returned as its holder table {v = VALUE}.
toml::table parse_value(const std::string& value, const std::string& label) {
  // One value only: a line break would let the rest of the text add keys or sections nobody checks.
  if (value.find_first_of("\n\r") != std::string::npos) {
    std::string shown;
    for (char c : label)
      shown += c == '\n' ? std::string("\\n") : c == '\r' ? std::string("\\r") : std::string(1, c);
    throw Error(shown + ": the value spans several lines; give one value (a key's value, no line breaks)");
  }
  toml::table holder;
  try {
    holder = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    const bool numeric = !value.empty() && value.find_first_not_of("+-0123456789._eE") == std::string::npos;
    if (numeric)
      throw Error(label + ": '" + value +
                  "' is not a number TOML can hold (integers are 64-bit); give a "
                  "smaller value");
    holder = toml::table{{"v", value}};  // a bare word is a string
  }
  if (holder.size() != 1) throw Error(label + ": give one value");
  return holder;
}

SceneDef load_scene_text(const std::string& text, const std::string& source,
                         const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << source << ": not valid TOML at line " << e.source().begin.line << ", column "
      << e.source().begin.column << ": " << e.description();
    throw Error(o.str());
  }
  return from_table(root, source, overrides);
}

SceneDef load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  // A folder, a device (/dev/zero) or a huge file is refused before reading: a scene is a small text file.
  SceneDef s = load_scene_text(read_regular_file(path, kMaxSceneBytes, "scene file"), path, overrides);
  if (s.name == "default") {
    // The run folder's name (out/NAME) from the file name, made safe rather than refused: any file can be
    // checked and run ("my scene.toml" → my_scene, ".hidden.toml" → hidden, "été.toml" → t): what
    // check_scene_name allows, each run of other bytes one '_', no '.', '-' or '_' at either end.
    const std::string file = path.substr(path.find_last_of('/') + 1);
    const std::string stem = file.substr(0, file.rfind('.') == 0 ? file.size() : file.rfind('.'));
    std::string name;
    for (const char c : stem) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '_' || c == '-' || c == '.';
      if (ok)
        name += c;
      else if (name.empty() || name.back() != '_')
        name += '_';
    }
    const auto first = name.find_first_not_of("._-"), last = name.find_last_not_of("._-");
    name = first == std::string::npos ? "scene" : name.substr(first, last - first + 1).substr(0, 128);
    s.name = name;
  }
  return s;
}

SceneDef load_run_scene(const std::string& path, const std::vector<std::string>& overrides) {
  return load_scene_text(read_regular_file(path, kMaxSceneBytes, "scene file"), path, overrides);
}

void apply_flag(SceneDef& s, const std::string& flag, const std::string& key, const std::string& value) {
  const auto dot = key.find('.');
  const auto& table = key_table();
  const auto it = std::find_if(table.begin(), table.end(), [&](const KeySpec& k) {
    return k.section == key.substr(0, dot) && k.key == key.substr(dot + 1);
  });
  if (it == table.end()) throw Error("apply_flag: no scene key " + key);
  const std::string where = flag + " " + value + " (" + key + ")";
  const toml::table holder = parse_value(value, where);
  it->read(s, *holder.get("v"), where);
  if (s.seconds) {
    s.cycles = cycles_of_seconds(*s.seconds, s.frequency, where);
    s.seconds.reset();
  }
}

SceneDef default_scene(const std::vector<std::string>& overrides) {
  return load_scene_text("[scene]\nname = \"default\"\n", "<built-in default>", overrides);
}

namespace {
toml::table build_toml(const SceneDef& s, bool physics_only) {
  toml::table root;
  for (const auto& k : key_table()) {
    if (physics_only && !k.physics) continue;
    if (!root.contains(k.section)) root.insert(k.section, toml::table{});
    k.write(s, *root[k.section].as_table());
  }
  // Derived values are written out so the file states every number the run used.
  if (!s.intruder_mass) root["intruders"].as_table()->insert("mass", s.intruder_mass_value());
  if (!s.amplitude && s.drive) root["drive"].as_table()->insert("amplitude", s.amplitude_value());
  if (s.explicit_particles()) {
    root["bed"].as_table()->erase("hosts");
    root["intruders"].as_table()->erase("count");
    toml::array list;
    for (const auto& p : s.particles) {
      toml::table t{{"species", p.species}, {"x", p.x}, {"z", p.z}, {"vx", p.vx}, {"vz", p.vz}};
      if (p.omega != 0) t.insert("omega", p.omega);  // frictionless scenes keep their physics hash
      list.push_back(t);
    }
    root.insert("particle", list);
  }
  return root;
}
}  // namespace

std::string to_toml(const SceneDef& s) {
  toml::table root = build_toml(s, false);
  // Γ and A are one quantity: keep only A so that re-loading does not see both.
  if (root["drive"]["amplitude"]) root["drive"].as_table()->erase("gamma");
  std::ostringstream o;
  o << "# resolved scene: every default written out\n" << root << "\n";
  return o.str();
}

std::string physics_toml(const SceneDef& s) {
  std::ostringstream o;
  o << build_toml(s, true);
  return o.str();
}

std::uint64_t physics_hash(const SceneDef& s) {
  const std::string t = physics_toml(s);
  return hash_bytes(t.data(), t.size());
}

std::string physics_difference(const std::string& a, const std::string& b) {
  auto lines = [](const std::string& t) {
    std::map<std::string, std::string> m;
    std::istringstream in(t);
    std::string line, section;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      if (line.front() == '[') {
        section = line;
        continue;
      }
      const auto eq = line.find(" = ");
      m[section + " " + line.substr(0, eq)] = eq == std::string::npos ? line : line.substr(eq + 3);
    }
    return m;
  };
  const auto ma = lines(a), mb = lines(b);
  for (const auto& [k, v] : ma) {
    auto it = mb.find(k);
    if (it == mb.end()) return k + " is only in the first";
    if (it->second != v) return k + ": " + v + " vs " + it->second;
  }
  for (const auto& [k, v] : mb)
    if (!ma.count(k)) return k + " is only in the second";
  return a == b ? "" : "particle lists differ";
}

std::vector<KeyDoc> key_docs() {
  std::vector<KeyDoc> out;
  const SceneDef def;
  for (const auto& k : key_table()) {
    toml::table t;
    k.write(def, t);
    std::ostringstream d;
    if (auto n = t[k.key].node()) {
      if (auto f = n->value_exact<double>()) {
        // Shortest text that reads back as the same double (toml++ prints 17 digits).
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, *f);
        d << "v = " << std::string(buf, r.ptr);
      } else {
        d << toml::table{{"v", *n}};
      }
    }
    std::string dv = d.str();
    const auto eq = dv.find("= ");
    dv = eq == std::string::npos ? "(derived)" : dv.substr(eq + 2);
    while (!dv.empty() && (dv.back() == '\n' || dv.back() == ' ')) dv.pop_back();
    out.push_back({k.section + "." + k.key, k.unit, k.range, dv, k.doc});
  }
  return out;
}

std::string keys_markdown() {
  std::ostringstream o;
  o << "# Scene files\n\n"
       "A scene is a TOML file. Every key below is optional; the defaults are the paper's bed (1000 hosts of "
       "2 mm "
       "and 3 g, 200 mm wide, two 6 mm intruders, k = 1e6 N/m, e = 0.9, f = 30 Hz, Γ = 3.6). Unknown "
       "sections and "
       "keys, wrong types and out-of-range values are refused with the key, the value and what is allowed "
       "(with the "
       "nearest valid key for a misspelling). Any key can be overridden on the command line: `--set "
       "section.key=value`. `vibrobed run` writes the resolved scene, every default written out, to "
       "`DIR/scene.toml`.\n\n"
       "Keys marked *physics* determine the trajectory: they form the physics hash that `--resume` and "
       "merging "
       "check. The others (run length, checkpoint cadence, outputs) can change between a run and its "
       "continuation, except `[stats]`: the accumulators are saved with their grid, observers and block "
       "length, so `--resume` refuses a changed `[stats]` key, naming it (start a new run to measure "
       "differently).\n\n"
       "An explicit particle list replaces the generated bed:\n\n"
       "```toml\n[[particle]]\nspecies = \"host\"   # or \"intruder\"\nx = 0.10           # m\nz = 0.01      "
       "     # m\n"
       "vx = 0.0           # m/s\nvz = -0.5          # m/s\n```\n\n"
       "With a list, bed.hosts and intruders.count must not be given, and run.settle_seconds and "
       "run.settle_cycles default to 0 (the scene starts exactly as written). Initial overlaps above 0.1 % "
       "of the "
       "smaller diameter are refused, naming the pair.\n\n";
  std::string section;
  const auto docs = key_docs();
  const auto& table = key_table();
  for (std::size_t i = 0; i < docs.size(); ++i) {
    const auto& d = docs[i];
    const std::string sec = d.key.substr(0, d.key.find('.'));
    if (sec != section) {
      section = sec;
      o << "\n## [" << sec
        << "]\n\n| key | unit | default | range | physics | meaning |\n|---|---|---|---|---|---|\n";
    }
    o << "| `" << d.key << "` | " << d.unit << " | " << d.def << " | " << d.range << " | "
      << (table[i].physics ? "yes" : "") << " | " << d.doc << " |\n";
  }
  o << output_keys_markdown();
  return o.str();
}

}  // namespace vb::scene
