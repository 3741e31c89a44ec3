#pragma once
// `vibrobed export DIR`: the [[export]] formats of a finished run folder, without simulating — its fields
// (DIR/fields: npy copies, vti maps) or its particles at the run's last checkpoint (DIR/checkpoint/state.ckpt
// with DIR/scene.toml: one VTK PolyData or LAMMPS dump snapshot, as the snapshot exports write them).
#include <string>
#include <vector>

namespace vb::pipeline {

struct ExportRunOptions {
  std::string dir;                  // the run folder
  std::string format = "npy";       // npy, vti, vtk, lammps
  std::vector<std::string> fields;  // npy, vti: these only (empty: all, vti: every map)
  std::string out;                  // empty: DIR/export/<format>
  std::string encoding = "binary";  // vtk: binary or ascii
  bool quiet = false;
};

// The folder the export writes: opt.out, or DIR/export/<format>.
std::string export_folder(const ExportRunOptions& o);
// Every check before anything is written: the folder is a run folder no run holds, the format and the
// options it takes, what it reads exists (fields named; the checkpoint and scene of a particle export), and
// the output folder is new or empty (never overwritten). Throws vb::Error naming the flag and the fix.
void check_export(const ExportRunOptions& o);
// Writes the export; returns the files written.
std::vector<std::string> export_run(const ExportRunOptions& o);

}  // namespace vb::pipeline
