// `vibrobed export DIR`: a finished run's exports without simulating (pipeline/export_run.hpp).
#include <CLI/CLI.hpp>
#include <memory>

#include "app/command_table.hpp"
#include "pipeline/export_run.hpp"

namespace vb::app {

void add_export_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<pipeline::ExportRunOptions>();
  auto* e = app.add_subcommand(
      "export",
      "write a finished run's exports without simulating: its fields (npy, vti) or its particles at "
      "the last checkpoint (vtk, lammps)");
  e->add_option("dir", o->dir, "run folder")->required();
  e->add_option(
      "--format", o->format,
      "npy (the fields' arrays), vti (maps as VTK images), vtk (particles as VTK PolyData) or lammps "
      "(particles as a LAMMPS dump); default npy");
  e->add_option("--fields", o->fields, "npy, vti: only these fields (default: all; vti: every map)")
      ->delimiter(',');
  e->add_option("--out,-o", o->out, "folder to write, new or empty (default DIR/export/FORMAT)");
  e->add_option("--encoding", o->encoding, "vtk: binary (default) or ascii");
  e->add_flag("--quiet,-q", o->quiet, "no summary line");
  table.add(e, [o] {
    pipeline::export_run(*o);
    return 0;
  });
}

}  // namespace vb::app
