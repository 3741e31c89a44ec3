#pragma once
// One mechanism for every TOML table the program reads (the scene's sections and its [[figure]], [[movie]],
// [[export]] tables, a viewer's view.toml): a table of keys, each with its section, unit, range, meaning, a
// reader that checks the value and names the key in its error, and a writer. Defaults are what a default-made
// struct writes, so docs and messages cannot drift from the code. Unknown keys get the nearest valid one.
// Header-only (target vb_keys): it needs toml++, which only the modules that read TOML link.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"

namespace vb::keys {

template <class T>
struct Key {
  std::string section, key, unit, range, doc;
  std::function<void(T&, const toml::node&, const std::string& where)> read;
  std::function<void(const T&, toml::table&)> write;  // inserts `key` into the section's table (or not)
  bool physics = true;                                // scene keys: part of the physics hash
};

[[noreturn]] inline void bad(const std::string& where, const std::string& why) {
  throw Error(where + " " + why);
}

inline std::string type_of(const toml::node& n) {
  return n.is_string()    ? "a string"
         : n.is_boolean() ? "a boolean"
         : n.is_array()   ? "an array"
         : n.is_table()   ? "a table"
                          : "another type";
}

inline double read_number(const toml::node& n, const std::string& where) {
  if (auto v = n.value_exact<double>()) return *v;
  if (auto v = n.value_exact<std::int64_t>()) return static_cast<double>(*v);
  bad(where, "must be a number, got " + type_of(n));
}

inline std::string range_text(double lo, double hi, bool lo_open) {
  if (hi >= std::numeric_limits<double>::max()) return (lo_open ? "> " : "≥ ") + format_number(lo, 17);
  return (lo_open ? "> " : "") + format_number(lo, 17) + " … " + format_number(hi, 17);
}

inline double read_ranged(const toml::node& n, const std::string& where, double lo, double hi, bool lo_open) {
  const double v = read_number(n, where);
  const bool ok = lo_open ? (v > lo && v <= hi) : (v >= lo && v <= hi);
  if (!ok)
    bad(where, "= " + format_number(v, 17) + " is out of range: allowed " + range_text(lo, hi, lo_open));
  return v;
}

inline std::int64_t read_integer(const toml::node& n, const std::string& where, std::int64_t lo,
                                 std::int64_t hi) {
  std::int64_t v;
  if (auto i = n.value_exact<std::int64_t>()) {
    v = *i;
  } else if (auto d = n.value_exact<double>(); d && std::floor(*d) == *d && std::fabs(*d) < 9e15) {
    v = static_cast<std::int64_t>(*d);
  } else {
    bad(where, "must be an integer");
  }
  if (v < lo || v > hi)
    bad(where, "= " + std::to_string(v) + " is out of range: allowed " + std::to_string(lo) + " … " +
                   std::to_string(hi));
  return v;
}

inline bool read_bool(const toml::node& n, const std::string& where) {
  if (auto b = n.value_exact<bool>()) return *b;
  bad(where, "must be true or false");
}

// A string, one of `allowed` when that is not empty.
inline std::string read_text(const toml::node& n, const std::string& where,
                             const std::vector<std::string>& allowed = {}) {
  auto v = n.value_exact<std::string>();
  if (!v) bad(where, "must be a string");
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), *v) == allowed.end()) {
    std::string a;
    for (const auto& x : allowed) a += (a.empty() ? "" : ", ") + (x.empty() ? "\"\"" : x);
    bad(where, "= '" + *v + "' is not allowed: choose one of " + a);
  }
  return *v;
}

// The nearest of `options` to a misspelt `word` ("" when none is close).
inline std::string nearest(const std::string& word, const std::vector<std::string>& options) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t bd = SIZE_MAX;
  for (const auto& o : options) {
    const std::size_t d = distance(word, o);
    if (d < bd) bd = d, best = o;
  }
  return bd <= std::max<std::size_t>(3, word.size() / 2) ? best : std::string();
}

// Keys of common kinds over a member of T.
template <class T>
Key<T> number(std::string sec, std::string key, double T::*m, double lo, double hi, bool lo_open,
              std::string unit, std::string doc, bool physics = true) {
  Key<T> k{sec, key, unit, range_text(lo, hi, lo_open), doc, {}, {}, physics};
  k.read = [=](T& s, const toml::node& n, const std::string& w) {
    s.*m = read_ranged(n, w, lo, hi, lo_open);
  };
  k.write = [=](const T& s, toml::table& t) { t.insert(key, s.*m); };
  return k;
}

template <class T>
Key<T> opt_number(std::string sec, std::string key, std::optional<double> T::*m, double lo, double hi,
                  bool lo_open, std::string unit, std::string doc, bool physics = true) {
  Key<T> k{sec, key, unit, range_text(lo, hi, lo_open), doc, {}, {}, physics};
  k.read = [=](T& s, const toml::node& n, const std::string& w) {
    s.*m = read_ranged(n, w, lo, hi, lo_open);
  };
  k.write = [=](const T& s, toml::table& t) {
    if (s.*m) t.insert(key, *(s.*m));
  };
  return k;
}

template <class T, class I>
Key<T> integer(std::string sec, std::string key, I T::*m, std::int64_t lo, std::int64_t hi, std::string unit,
               std::string doc, bool physics = true) {
  Key<T> k{sec, key, unit, std::to_string(lo) + " … " + std::to_string(hi), doc, {}, {}, physics};
  k.read = [=](T& s, const toml::node& n, const std::string& w) {
    s.*m = static_cast<I>(read_integer(n, w, lo, hi));
  };
  k.write = [=](const T& s, toml::table& t) { t.insert(key, static_cast<std::int64_t>(s.*m)); };
  return k;
}

template <class T>
Key<T> boolean(std::string sec, std::string key, bool T::*m, std::string doc, bool physics = true) {
  Key<T> k{sec, key, "", "true/false", doc, {}, {}, physics};
  k.read = [=](T& s, const toml::node& n, const std::string& w) { s.*m = read_bool(n, w); };
  k.write = [=](const T& s, toml::table& t) { t.insert(key, s.*m); };
  return k;
}

// A string member; `allowed` (when given) is also the range shown.
template <class T>
Key<T> text(std::string sec, std::string key, std::string T::*m, std::vector<std::string> allowed,
            std::string range, std::string doc, bool physics = true) {
  if (range.empty()) {
    for (const auto& a : allowed) range += (range.empty() ? "" : " | ") + (a.empty() ? "''" : a);
  }
  Key<T> k{sec, key, "", range, doc, {}, {}, physics};
  k.read = [=](T& s, const toml::node& n, const std::string& w) { s.*m = read_text(n, w, allowed); };
  k.write = [=](const T& s, toml::table& t) { t.insert(key, s.*m); };
  return k;
}

// A value as TOML text: strings quoted, numbers with every digit they need to read back the same.
inline std::string toml_text(const toml::node& n) {
  if (const auto* s = n.as_string()) return "\"" + s->get() + "\"";
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* d = n.as_floating_point()) {
    std::string t = format_shortest(d->get());
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // a float stays a float
    return t;
  }
  if (const auto* a = n.as_array()) {
    std::string t = "[";
    for (std::size_t k = 0; k < a->size(); ++k) t += (k ? ", " : "") + toml_text((*a)[k]);
    return t + "]";
  }
  if (const auto* t = n.as_table()) {
    std::ostringstream o;
    o << *t;
    return o.str();
  }
  return "?";
}

// The value `k` writes for `t` as TOML text ("(derived)" when it writes none): how docs show a default.
template <class T>
std::string value_text(const Key<T>& k, const T& t) {
  if (!k.write) return "(derived)";
  toml::table tb;
  k.write(t, tb);
  const toml::node* n = tb.get(k.key);
  if (!n) return "(derived)";
  std::string v = toml_text(*n);
  if (n->is_string()) v = "'" + v.substr(1, v.size() - 2) + "'";
  return v;
}

// Reads table `tb` of section `sec` into `t` through `keys`. where(key, node) names a key in messages;
// unknown(key, node, nearest) is the message refusing a key the section lacks (nearest: "" when none is
// close).
template <class T, class Where, class Unknown>
void read_table(T& t, const toml::table& tb, const std::vector<Key<T>>& keys, const std::string& sec,
                Where where, Unknown unknown) {
  for (auto&& [kk, kv] : tb) {
    const std::string key(kk.str());
    const auto it = std::find_if(keys.begin(), keys.end(),
                                 [&](const Key<T>& k) { return k.section == sec && k.key == key; });
    if (it == keys.end()) {
      std::vector<std::string> names;
      for (const auto& k : keys)
        if (k.section == sec) names.push_back(k.key);
      throw Error(unknown(key, kv, nearest(key, names)));
    }
    it->read(t, kv, where(key, kv));
  }
}

}  // namespace vb::keys
