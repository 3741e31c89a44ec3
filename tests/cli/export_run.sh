#!/usr/bin/env bash
# Issue 28 §5: `vibrobed export DIR` writes a finished run's exports without simulating — the particles of
# its last checkpoint as a LAMMPS dump or VTK PolyData (with the floor's height and velocity, read back by the
# Python loader), its fields as NPY copies (the same bytes) or VTK images — and refuses bad input with one
# error before writing anything, never overwriting an export.
set -uo pipefail
bin=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"; mkdir -p "$work"
cd "$work" || exit 1
source "$here/probe_lib.sh"

# A finished run with its checkpoint (150 hosts + 2 intruders), and a copy of a published run with fields.
"$bin" run "$here/../data/small.toml" --out run --cycles 4 -q > run.log 2>&1 || fail "the run failed: $(tail -3 run.log)"
cp -r "$here/../../docs/results/two09" fields_run

# Particles: one dump frame of all 152 particles at the checkpoint's step; the floor's height is the box's
# y lower bound.
"$bin" export run --format lammps -q || fail "export --format lammps exited $?"
dump=run/export/lammps/dump.lammpstrj
[ -f "$dump" ] || fail "no $dump"
[ "$(sed -n '/NUMBER OF ATOMS/{n;p}' "$dump")" = 152 ] || fail "the dump does not hold 152 atoms"
[ "$(sed -n '/ITEM: ATOMS/,$p' "$dump" | tail -n +2 | wc -l)" -eq 152 ] || fail "the dump lists other than 152 atoms"
sum=$(md5sum "$dump")
# Again: refused, the dump untouched.
expect_error "never overwrites" export run --format lammps
[ "$(md5sum "$dump")" = "$sum" ] || fail "a refused export changed $dump"

# VTK: the same state, read back by the loader: 152 points, the floor's height equal to the dump's box, and
# its velocity within the drive's amplitude × ω (small.toml: Γ = 3.6 at 30 Hz, A ω = Γ g / ω = 0.187 m/s).
"$bin" export run --format vtk -o vtk -q || fail "export --format vtk exited $?"
floor=$(sed -n '/BOX BOUNDS/{n;n;p}' "$dump" | cut -d' ' -f1)
PYTHONPATH=$here/../../python /usr/bin/python3 - "$floor" <<'PY' || fail "the loader does not read the export back"
import sys
from vibrobed.snapshots import read_pvd
s = read_pvd("vtk/particles.pvd")
assert len(s) == 1 and len(s[0].x) == 152, len(s)
assert abs(s[0].floor_z - float(sys.argv[1])) < 1e-15, (s[0].floor_z, sys.argv[1])
assert s[0].floor_vz is not None and abs(s[0].floor_vz) <= 3.6 * 9.81 / (2 * 3.141592653589793 * 30) * 1.001, s[0].floor_vz
PY

# Fields: NPY copies of exactly the named fields, byte for byte; VTK images, one per phase slice and a .pvd.
"$bin" export fields_run --fields dn2_b3,force_md -o npy -q || fail "export --format npy exited $?"
cmp -s npy/dn2_b3.npy fields_run/fields/dn2_b3.npy || fail "npy/dn2_b3.npy differs from the run's"
[ ! -e npy/dk2_b3.npy ] || fail "an unnamed field was exported"
"$bin" export fields_run --format vti --fields dn2_b3 -o vti -q || fail "export --format vti exited $?"
[ "$(ls vti/dn2_b3_*.vti | wc -l)" -eq 20 ] && [ -f vti/dn2_b3.pvd ] || fail "vti: not 20 slices and a .pvd"

# Bad input: one error each, before anything is written.
expect_error "is not a run folder" export "$work/vtk" --format lammps -o x1
expect_error "--format xyz is not one of npy, vti" export run --format xyz -o x2
expect_error "has no field 'nope'" export fields_run --fields nope -o x3
expect_error "--format vti writes maps only" export fields_run --format vti --fields force_md -o x4
expect_error "leave --fields out" export run --format vtk --fields dn1 -o x5
expect_error "has no checkpoint" export fields_run --format lammps -o x6
expect_error "has no fields" export run --format npy -o x7
for d in x1 x2 x3 x4 x5 x6 x7; do [ ! -e $d ] || fail "a refused export created $d"; done
probes_done
