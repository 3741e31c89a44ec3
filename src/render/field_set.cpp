#include "render/field_set.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/npy.hpp"

namespace vb::render {

FieldSet::FieldSet(std::vector<Field> fields, std::string source)
    : fields_(std::move(fields)), source_(std::move(source)) {}

FieldSet FieldSet::load(const std::string& dir) {
  return FieldSet(io::read_fields(dir), dir);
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
