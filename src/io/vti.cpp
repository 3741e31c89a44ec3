#include "io/vti.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/snapshots.hpp"

namespace vb::io {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t(std::uint8_t(in[i])) << 16) |
                            (std::uint32_t(std::uint8_t(in[i + 1])) << 8) | std::uint8_t(in[i + 2]);
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16;
    out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const std::uint32_t v =
        (std::uint32_t(std::uint8_t(in[i])) << 16) | (std::uint32_t(std::uint8_t(in[i + 1])) << 8);
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

// VTK's inline binary: the byte count (UInt64, the file's header_type) and the little-endian data, encoded
// together as one base64 block.
std::string binary_block(const double* v, std::size_t n) {
  std::string raw(sizeof(std::uint64_t) + n * sizeof(double), '\0');
  const std::uint64_t bytes = n * sizeof(double);
  std::memcpy(raw.data(), &bytes, sizeof bytes);
  std::memcpy(raw.data() + sizeof bytes, v, n * sizeof(double));
  return base64(raw);
}

// The pixel size along an axis of evenly spaced pixel centres (1 for a single pixel: no size is known).
double spacing(const Axis& a, const std::string& field) {
  if (a.size() < 2) return 1;
  const double d = (a.coords.back() - a.coords.front()) / static_cast<double>(a.size() - 1);
  for (std::size_t i = 1; i < a.size(); ++i)
    if (std::fabs(a.coords[i] - a.coords[i - 1] - d) > 1e-6 * std::fabs(d))
      throw Error("field " + field + ": its " + a.name +
                  " pixels are not evenly spaced, so it is no VTK image");
  return d;
}

std::string slice_file(const Field& f, std::size_t k) {
  char b[32];  // any 64-bit number
  std::snprintf(b, sizeof b, "_%03zu.vti", k);
  return f.name + b;
}

}  // namespace

bool is_vti_map(const Field& f) {
  return f.axes.size() == 3 && f.axes[0].name == "slice" && f.axes[1].name == "z" && f.axes[2].name == "x" &&
         f.axes[0].size() > 0 && f.axes[1].size() > 0 && f.axes[2].size() > 0 && f.value.size() == f.size();
}

std::string vti_text(const Field& f, std::size_t k) {
  if (!is_vti_map(f)) throw Error("field " + f.name + " is not a map [slice, z, x]: it has no VTK image");
  const Axis &z = f.axes[1], &x = f.axes[2];
  const std::size_t nx = x.size(), nz = z.size(), plane = nx * nz, ns = f.axes[0].size();
  if (k >= ns) throw Error("field " + f.name + " has no slice " + std::to_string(k));
  const std::string extent = "0 " + std::to_string(nx - 1) + " 0 " + std::to_string(nz - 1) + " 0 0";
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n<ImageData WholeExtent=\""
    << extent << "\" Origin=\"" << num(x.coords[0]) << ' ' << num(z.coords[0]) << " 0\" Spacing=\""
    << num(spacing(x, f.name)) << ' ' << num(spacing(z, f.name)) << " 1\">\n"
    << "<FieldData>\n<DataArray type=\"Int64\" Name=\"slice\" NumberOfTuples=\"1\" format=\"ascii\">" << k
    << "</DataArray>\n<DataArray type=\"Int64\" Name=\"slices\" NumberOfTuples=\"1\" format=\"ascii\">" << ns
    << "</DataArray>\n<DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">"
    << num(static_cast<double>(k) / static_cast<double>(ns)) << "</DataArray>\n</FieldData>\n"
    << "<Piece Extent=\"" << extent << "\">\n<PointData Scalars=\"" << f.name << "\">\n"
    << "<DataArray type=\"Float64\" Name=\"" << f.name << "\" format=\"binary\">\n"
    << binary_block(f.value.data() + k * plane, plane) << "\n</DataArray>\n";
  if (f.error.size() == f.value.size())
    o << "<DataArray type=\"Float64\" Name=\"" << f.name << "_error\" format=\"binary\">\n"
      << binary_block(f.error.data() + k * plane, plane) << "\n</DataArray>\n";
  o << "</PointData>\n<CellData>\n</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
  return o.str();
}

std::vector<std::string> write_vti_map(const std::string& dir, const Field& f) {
  make_dirs(dir);
  std::vector<std::string> files;
  std::vector<std::pair<double, std::string>> entries;
  if (!is_vti_map(f)) throw Error("field " + f.name + " is not a map [slice, z, x]: it has no VTK image");
  const std::size_t ns = f.axes[0].size();
  for (std::size_t k = 0; k < ns; ++k) {
    write_file_atomic(dir + "/" + slice_file(f, k), vti_text(f, k));
    files.push_back(dir + "/" + slice_file(f, k));
    entries.emplace_back(static_cast<double>(k) / static_cast<double>(ns), slice_file(f, k));
  }
  write_file_atomic(dir + "/" + f.name + ".pvd", pvd_text(entries));
  files.push_back(dir + "/" + f.name + ".pvd");
  return files;
}

}  // namespace vb::io
