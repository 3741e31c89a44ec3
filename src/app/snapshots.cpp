#include "app/sampling.hpp"
#include "app/snapshots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "scene/physics.hpp"

namespace vb::app {

void write_vtp(std::ostream& out, const dem::Sample& s) {
  const std::size_t n = s.x.size();
  out.precision(9);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "<PolyData>\n<Piece NumberOfPoints=\""
      << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
         "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
         "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << s.radius[i] << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << s.vx[i] << ' ' << s.vz[i] << " 0\n";
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"species\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << static_cast<int>(s.species[i]) << '\n';
  out << "</DataArray>\n</PointData>\n<Points>\n"
         "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << s.x[i] << ' ' << s.z[i] << " 0\n";
  out << "</DataArray>\n</Points>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
         "format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << i << '\n';
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << i + 1 << '\n';
  out << "</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";
}

void write_lammps_frame(std::ostream& out, const dem::Sample& s) {
  const std::size_t n = s.x.size();
  double top_m = s.floor_z;
  for (std::size_t i = 0; i < n; ++i) top_m = std::max(top_m, s.z[i] + s.radius[i]);
  out.precision(9);
  // x periodic; the bed's height is y (fixed boundaries from the floor up to the highest particle's top).
  out << "ITEM: TIMESTEP\n"
      << s.step << "\nITEM: NUMBER OF ATOMS\n"
      << n << "\nITEM: BOX BOUNDS pp ff pp\n"
      << 0.0 << ' ' << s.width << '\n'
      << s.floor_z << ' ' << top_m << "\n-0.5 0.5\n"
      << "ITEM: ATOMS id type x y z vx vy vz radius\n";
  for (std::size_t i = 0; i < n; ++i)
    out << i + 1 << ' ' << static_cast<int>(s.species[i]) + 1 << ' ' << s.x[i] << ' ' << s.z[i] << " 0 "
        << s.vx[i] << ' ' << s.vz[i] << " 0 " << s.radius[i] << '\n';
}

std::int64_t export_snapshots(const scene::SceneDef& s, const scene::ExportSpec& e, const std::string& dir) {
  const dem::WorldParams prm = scene::make_world_params(s);
  const std::int64_t spc = prm.steps_per_cycle();
  const std::int64_t stride = sample_stride(e.rate, s.frequency, spc, "export.rate");
  const std::string out = dir + "/export/" + e.format;
  io::make_dirs(out);

  dem::World w(prm, scene::initial_particles(s, prm));
  const std::int64_t start = run_to_measurement(w, s);
  const std::int64_t end = start + std::llround(e.seconds * s.frequency) * spc;
  std::ostringstream lammps, pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  std::int64_t count = 0;
  for (std::int64_t ds = w.drive_step(); ds <= end; ds = w.drive_step()) {
    if ((ds - start) % stride == 0) {
      const dem::Sample smp = w.sample();
      if (e.format == "vtk") {
        char name[48];
        std::snprintf(name, sizeof name, "particles_%05lld.vtp", static_cast<long long>(count));
        std::ostringstream vtp;
        write_vtp(vtp, smp);
        io::write_file_atomic(out + "/" + name, vtp.str());
        pvd << "<DataSet timestep=\"" << smp.time << "\" file=\"" << name << "\"/>\n";
      } else {
        write_lammps_frame(lammps, smp);
      }
      ++count;
    }
    if (ds == end) break;
    w.step();
  }
  if (e.format == "vtk") {
    pvd << "</Collection>\n</VTKFile>\n";
    io::write_file_atomic(out + "/particles.pvd", pvd.str());
  } else {
    io::write_file_atomic(out + "/dump.lammpstrj", lammps.str());
  }
  std::printf("  %s: %lld snapshots\n", out.c_str(), static_cast<long long>(count));
  return count;
}

}  // namespace vb::app
