#include "io/snapshots.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace vb::io {
namespace {

// Appended raw data: each array a UInt64 byte count, then its bytes (the header_type of the file).
class Appended {
 public:
  template <class T>
  std::size_t add(const std::vector<T>& v) {
    const std::size_t offset = bytes_.size();
    const std::uint64_t n = v.size() * sizeof(T);
    put(&n, sizeof n);
    put(v.data(), n);
    return offset;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void put(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

void write_vtp(std::ostream& out, const ParticleSnapshot& s, bool binary) {
  const std::size_t n = s.x.size();
  std::vector<std::int64_t> id(n), offsets(n);
  std::vector<double> radius(s.radius.begin(), s.radius.end()), vel(3 * n), pts(3 * n);
  std::vector<std::uint8_t> species(s.species.begin(), s.species.end());
  species.resize(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    id[i] = static_cast<std::int64_t>(i) + 1;
    offsets[i] = static_cast<std::int64_t>(i) + 1;
    vel[3 * i] = s.vx[i];
    vel[3 * i + 1] = s.vz[i];
    pts[3 * i] = s.x[i];
    pts[3 * i + 1] = s.z[i];
  }
  std::vector<std::int64_t> connectivity(id.begin(), id.end());
  for (auto& c : connectivity) --c;
  Appended app;
  std::ostringstream body;
  auto array = [&](const char* type, const char* name, int comps, auto& v) {
    body << "<DataArray type=\"" << type << "\"" << (name[0] ? std::string(" Name=\"") + name + "\"" : "")
         << (comps > 1 ? " NumberOfComponents=\"" + std::to_string(comps) + "\"" : "");
    if (binary) {
      body << " format=\"appended\" offset=\"" << app.add(v) << "\"/>\n";
      return;
    }
    body << " format=\"ascii\">\n";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if constexpr (std::is_floating_point_v<typename std::decay_t<decltype(v)>::value_type>)
        body << num(v[i]);
      else
        body << static_cast<long long>(v[i]);
      body << ((i + 1) % comps == 0 ? '\n' : ' ');
    }
    body << "</DataArray>\n";
  };
  body << "<FieldData>\n<DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">"
       << num(s.time) << "</DataArray>\n<DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" "
       << "format=\"ascii\">" << s.step << "</DataArray>\n<DataArray type=\"Float64\" Name=\"floor_z\" "
       << "NumberOfTuples=\"1\" format=\"ascii\">" << num(s.floor_z)
       << "</DataArray>\n<DataArray type=\"Float64\" "
       << "Name=\"floor_vz\" NumberOfTuples=\"1\" format=\"ascii\">" << num(s.floor_vz)
       << "</DataArray>\n</FieldData>\n";
  body << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
       << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
       << "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  array("Int64", "id", 1, id);
  array("Float64", "radius", 1, radius);
  array("Float64", "velocity", 3, vel);
  array("UInt8", "species", 1, species);
  if (!s.omega.empty()) {
    std::vector<double> omega(s.omega.begin(), s.omega.end()), theta(s.theta.begin(), s.theta.end());
    array("Float64", "omega", 1, omega);
    array("Float64", "theta", 1, theta);
  }
  body << "</PointData>\n<Points>\n";
  array("Float64", "", 3, pts);
  body << "</Points>\n<Verts>\n";
  array("Int64", "connectivity", 1, connectivity);
  array("Int64", "offsets", 1, offsets);
  body << "</Verts>\n</Piece>\n";
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n<PolyData>\n"
      << body.str() << "</PolyData>\n";
  if (binary) out << "<AppendedData encoding=\"raw\">\n_" << app.bytes() << "\n</AppendedData>\n";
  out << "</VTKFile>\n";
}

void write_lammps_frame(std::ostream& out, const ParticleSnapshot& s) {
  const std::size_t n = s.x.size();
  double top_m = s.floor_z, r_min = 0;
  for (std::size_t i = 0; i < n; ++i) {
    top_m = std::max(top_m, s.z[i] + s.radius[i]);
    r_min = i == 0 ? s.radius[i] : std::min(r_min, s.radius[i]);
  }
  const double slab = r_min > 0 ? r_min : 0.5e-3;
  const bool rotates = !s.omega.empty();
  // x periodic; the bed's height is y (fixed boundaries from the floor up to the highest particle's top); z
  // is a thin slab around the disks' plane.
  out << "ITEM: UNITS\nsi\nITEM: TIME\n"
      << num(s.time) << "\nITEM: TIMESTEP\n"
      << s.step << "\nITEM: NUMBER OF ATOMS\n"
      << n << "\nITEM: BOX BOUNDS pp ff pp\n0 " << num(s.width) << '\n'
      << num(s.floor_z) << ' ' << num(top_m) << '\n'
      << num(-slab) << ' ' << num(slab) << "\nITEM: ATOMS id type x y z vx vy vz fx fy fz radius"
      << (rotates ? " omegaz theta\n" : "\n");
  for (std::size_t i = 0; i < n; ++i) {
    out << i + 1 << ' ' << (s.species.empty() ? 1 : static_cast<int>(s.species[i]) + 1) << ' ' << num(s.x[i])
        << ' ' << num(s.z[i]) << " 0 " << num(s.vx[i]) << ' ' << num(s.vz[i]) << " 0 "
        << (s.fx.empty() ? "0" : num(s.fx[i])) << ' ' << (s.fz.empty() ? "0" : num(s.fz[i])) << " 0 "
        << num(s.radius[i]);
    if (rotates) out << ' ' << num(s.omega[i]) << ' ' << num(s.theta[i]);
    out << '\n';
  }
}

std::string pvd_text(const std::vector<std::pair<double, std::string>>& entries) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : entries) o << "<DataSet timestep=\"" << num(t) << "\" file=\"" << f << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  return o.str();
}

}  // namespace vb::io
