#include "render/field_set.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/npy.hpp"

namespace vb::render {

FieldSet::FieldSet(std::vector<Field> fields, std::string source)
    : fields_(std::move(fields)), source_(std::move(source)) {}

namespace {
// A scalar of summary.json's stats.scalars: {"value": …}; NaN where it is missing.
double scalar_value(const nlohmann::json& scalars, const char* key) {
  if (!scalars.is_object() || !scalars.contains(key)) return NAN;
  const nlohmann::json& s = scalars[key];
  const nlohmann::json v = s.is_object() ? s.value("value", nlohmann::json()) : s;
  return v.is_number() ? v.get<double>() : NAN;
}
}  // namespace

RunStatistics read_run_statistics(const std::string& dir, double period_s) {
  RunStatistics r;
  r.period_s = period_s;
  const std::string path = dir + "/summary.json";
  if (!io::file_exists(path)) return r;
  nlohmann::json j;
  try {
    const auto bytes = io::read_file(path, std::uint64_t{1} << 30, "run summary");
    j = nlohmann::json::parse(bytes.begin(), bytes.end());
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + " is not valid JSON (" + e.what() + "): `vibrobed analyze " + dir + "` rewrites it");
  }
  if (!j.is_object() || !j.contains("stats") || !j["stats"].is_object()) return r;
  const nlohmann::json& st = j["stats"];
  const nlohmann::json sc = st.value("scalars", nlohmann::json::object());
  r.cycles = scalar_value(sc, "cycles");
  const double blocks = scalar_value(sc, "blocks"), runs = scalar_value(sc, "runs");
  if (std::isfinite(blocks)) r.blocks = static_cast<int>(std::lround(blocks));
  if (std::isfinite(runs)) r.runs = static_cast<int>(std::lround(runs));
  const nlohmann::json bc = st.value("block_cycles", nlohmann::json());
  if (bc.is_number()) r.block_cycles = bc.get<double>();
  return r;
}

FieldSet FieldSet::load(const std::string& dir) {
  FieldSet fs(io::read_fields(dir), dir);
  fs.statistics_ = read_run_statistics(dir, fs.attr("period_s", 1.0 / fs.attr("frequency_hz", NAN)));
  return fs;
}

const Field* FieldSet::find(const std::string& name) const {
  for (const auto& f : fields_)
    if (f.name == name) return &f;
  return nullptr;
}

std::vector<std::string> FieldSet::names() const {
  std::vector<std::string> n;
  for (const auto& f : fields_) n.push_back(f.name);
  return n;
}

const Field& FieldSet::require(const std::string& name, const std::string& purpose) const {
  if (const Field* f = find(name)) return *f;
  std::string have;
  for (const auto& n : names()) have += (have.empty() ? "" : ", ") + n;
  throw Error("no field '" + name + "' in " + source_ + "/fields (needed for " + purpose +
              "); it has: " + (have.empty() ? "nothing" : have));
}

double FieldSet::attr(const std::string& key, double fallback, const Field* first) const {
  if (first) {
    auto it = first->attrs.find(key);
    if (it != first->attrs.end()) return it->second;
  }
  for (const auto& f : fields_) {
    auto it = f.attrs.find(key);
    if (it != f.attrs.end()) return it->second;
  }
  return fallback;
}

bool FieldSet::has_attr(const std::string& key) const {
  for (const auto& f : fields_)
    if (f.attrs.count(key)) return true;
  return false;
}

void require_map(const Field& f) {
  if (f.axes.size() != 3 || f.axes[0].name != "slice" || f.axes[1].name != "z" || f.axes[2].name != "x")
    throw Error("field '" + f.name + "' is not a map with axes [slice, z, x] (it has " +
                std::to_string(f.axes.size()) + " axes); choose a map field such as dn1 or dk1");
  for (int a = 1; a <= 2; ++a) {
    const auto& c = f.axes[a].coords;
    if (c.size() < 2)
      throw Error("field '" + f.name + "': axis " + f.axes[a].name + " needs at least 2 pixels");
    const double step = (c.back() - c.front()) / (c.size() - 1);
    for (std::size_t i = 1; i < c.size(); ++i)
      if (!(std::fabs(c[i] - c[i - 1] - step) <= 1e-6 * std::fabs(step)))
        throw Error("field '" + f.name + "': axis " + f.axes[a].name +
                    " is not evenly spaced increasing pixel centres, which maps need");
  }
}

Grid map_grid(const Field& f, int slice) {
  require_map(f);
  if (slice < 0 || static_cast<std::size_t>(slice) >= f.axes[0].size())
    throw Error("slice " + std::to_string(slice) + " is outside field '" + f.name + "' (slices 0–" +
                std::to_string(f.axes[0].size() - 1) + ")");
  const auto& z = f.axes[1].coords;
  const auto& x = f.axes[2].coords;
  Grid g;
  g.nx = static_cast<int>(x.size());
  g.nz = static_cast<int>(z.size());
  const double dx = (x.back() - x.front()) / (x.size() - 1), dz = (z.back() - z.front()) / (z.size() - 1);
  g.x0 = x.front() - 0.5 * dx;
  g.x1 = x.back() + 0.5 * dx;
  g.z0 = z.front() - 0.5 * dz;
  g.z1 = z.back() + 0.5 * dz;
  g.values.resize(x.size() * z.size());
  const std::size_t base = f.offset({static_cast<std::size_t>(slice), 0, 0});
  for (std::size_t i = 0; i < g.values.size(); ++i) g.values[i] = static_cast<float>(f.value[base + i]);
  return g;
}

namespace {
std::vector<double> row(const Field& f, const std::vector<double>& data, std::optional<std::size_t> bin) {
  if (f.axes.empty() || f.axes.back().name != "slice" || f.axes.size() > 2 ||
      (f.axes.size() == 2) != bin.has_value())
    throw Error("field '" + f.name + "' is not a " + (bin ? "[bin, slice] table" : "[slice] series"));
  const std::size_t n = f.axes.back().size();
  if (data.empty()) return std::vector<double>(n, NAN);
  if (bin && *bin >= f.axes[0].size())
    throw Error("bin " + std::to_string(*bin) + " is outside field '" + f.name + "' (bins 0–" +
                std::to_string(f.axes[0].size() - 1) + ")");
  const std::size_t o = bin ? *bin * n : 0;
  return std::vector<double>(data.begin() + o, data.begin() + o + n);
}
}  // namespace

std::vector<double> series(const Field& f, std::optional<std::size_t> bin) {
  return row(f, f.value, bin);
}
std::vector<double> series_error(const Field& f, std::optional<std::size_t> bin) {
  return row(f, f.error, bin);
}

}  // namespace vb::render
