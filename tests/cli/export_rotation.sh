#!/usr/bin/env bash
# Issue 25 §3: the particle exports carry rotation when the disks rotate — the LAMMPS dump's omegaz and theta
# columns and the VTK arrays omega and theta, from a frictional run's checkpoint (`vibrobed export`), read back
# by the Python loader as Snapshot.omega and .theta — and a frictionless run's exports have none of them (its
# dump's ATOMS line is the one it always was; the loader gives None).
set -uo pipefail
bin=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"; mkdir -p "$work"
cd "$work" || exit 1
source "$here/probe_lib.sh"

"$bin" run "$here/../data/small.toml" --set contact.friction=0.3 --out fric --cycles 2 -q > fric.log 2>&1 ||
  fail "the frictional run failed: $(tail -3 fric.log)"
"$bin" run "$here/../data/small.toml" --out plain --cycles 2 -q > plain.log 2>&1 ||
  fail "the frictionless run failed: $(tail -3 plain.log)"
for r in fric plain; do
  "$bin" export $r --format lammps -o $r-lammps -q || fail "export $r --format lammps exited $?"
  "$bin" export $r --format vtk -o $r-vtk -q || fail "export $r --format vtk exited $?"
done
atoms="ITEM: ATOMS id type x y z vx vy vz fx fy fz radius"
[ "$(grep '^ITEM: ATOMS' plain-lammps/dump.lammpstrj)" = "$atoms" ] || fail "the frictionless dump's columns changed"
[ "$(grep '^ITEM: ATOMS' fric-lammps/dump.lammpstrj)" = "$atoms omegaz theta" ] ||
  fail "the frictional dump lacks omegaz theta: $(grep '^ITEM: ATOMS' fric-lammps/dump.lammpstrj)"
grep -q 'Name="omega"' plain-vtk/particles_00000.vtp && fail "the frictionless .vtp has an omega array"
grep -q 'Name="omega"' fric-vtk/particles_00000.vtp && grep -q 'Name="theta"' fric-vtk/particles_00000.vtp ||
  fail "the frictional .vtp lacks omega or theta"

# Read back: both formats give the same ω and θ (the dump's 17 digits are exact); after 2 settled cycles at
# μ = 0.3 most disks have turned (ω ≠ 0, θ ≠ 0), and none spins faster than a disk rolling at 10 m/s
# (|ω| r ≤ 10 m/s: the bed's speeds are of order A ω = 0.19 m/s, so only a wrong unit or column breaks it).
PYTHONPATH=$here/../../python /usr/bin/python3 - <<'PY' || fail "the loader does not read rotation back"
import numpy as np
from vibrobed.snapshots import read_lammps_dump, read_pvd
d, v = read_lammps_dump("fric-lammps/dump.lammpstrj")[0], read_pvd("fric-vtk/particles.pvd")[0]
assert d.omega is not None and v.omega is not None and len(d.omega) == len(v.omega) == 152
assert np.array_equal(d.omega, v.omega) and np.array_equal(d.theta, v.theta), "lammps and vtk differ"
assert np.count_nonzero(d.omega) > 100 and np.count_nonzero(d.theta) > 100, np.count_nonzero(d.omega)
assert np.all(np.abs(d.omega) * d.radius <= 10), np.max(np.abs(d.omega) * d.radius)
for s in (read_lammps_dump("plain-lammps/dump.lammpstrj")[0], read_pvd("plain-vtk/particles.pvd")[0]):
    assert s.omega is None and s.theta is None, "a frictionless snapshot has rotation"
PY

# The rotational energy per pixel: a frictional one-intruder run against a frictional reference has kr0, kr0_z,
# kr1 and dkr1 (positive energies: every host turns), a frictionless pair of runs none of them.
scene='[bed]\nhosts = 150\nwidth = 0.03\n[intruders]\ncount = %d\ndiameter = 0.004\n[run]\nsettle_seconds = 0.05\nsettle_cycles = 2\ncycles = 4\nseed = 3\n[stats]\nenabled = true\nblock_cycles = 2\n'
printf "$scene" 0 > ref.toml
{ printf "$scene" 1; printf 'reference = "%s"\n' REF; } > one.toml
for f in 0 0.3; do
  "$bin" run ref.toml --set contact.friction=$f --out ref$f -q > ref$f.log 2>&1 || fail "reference at μ = $f: $(tail -2 ref$f.log)"
  sed "s#REF#ref$f#" one.toml > one$f.toml
  "$bin" run one$f.toml --set contact.friction=$f --out one$f -q > one$f.log 2>&1 || fail "run at μ = $f: $(tail -2 one$f.log)"
done
for n in kr0 kr0_z kr1 dkr1; do
  [ -f one0.3/fields/$n.npy ] || fail "the frictional run has no $n"
  [ ! -e one0/fields/$n.npy ] || fail "the frictionless run has $n"
done
/usr/bin/python3 -c 'import numpy as np, sys; k = np.load(sys.argv[1]); assert np.nanmax(k) > 0 and np.nanmin(k) >= 0, (np.nanmin(k), np.nanmax(k))' \
  one0.3/fields/kr1.npy || fail "kr1 is not a positive energy"
probes_done
