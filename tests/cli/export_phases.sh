#!/usr/bin/env bash
# Issue 28 §5: particle snapshots at chosen drive phases ([[export]] phases = [...], ωt/2π) instead of one per
# 1/rate s: the plan counts them, each snapshot lies on one of the phases (its time × f, modulo 1) with the
# floor where the drive puts it then (z = −A cos ωt, v = A ω sin ωt), and a bad list is one error naming it.
set -uo pipefail
bin=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"; mkdir -p "$work"
cd "$work" || exit 1
source "$here/probe_lib.sh"

{ cat "$here/../data/small.toml"; cat <<'TOML'
[[export]]
format = "lammps"
phases = [0, 0.25, 0.5]
seconds = 0.1
[[export]]
format = "vtk"
phases = [0.1, 0.6]
start = 0.0333333333333
seconds = 0.0666666666667
TOML
} > phases.toml
# 3 cycles × 3 phases and the window's closing phase 0; 2 cycles × 2 phases (neither on the closing step).
"$bin" plan phases.toml > plan.txt 2>&1 || fail "plan failed: $(tail -3 plan.txt)"
grep -q "export 0: 10 lammps snapshots" plan.txt || fail "the plan does not count 10 dump frames: $(cat plan.txt)"
grep -q "export 1: 4 vtk snapshots" plan.txt || fail "the plan does not count 4 vtk snapshots: $(cat plan.txt)"
"$bin" run phases.toml --out run -q > run.log 2>&1 || fail "the run failed: $(tail -3 run.log)"
PYTHONPATH=$here/../../python /usr/bin/python3 - <<'PY' || fail "the snapshots are not at their phases"
import math
import numpy as np
from vibrobed.snapshots import read_lammps_dump, read_pvd
f, gamma, g = 30.0, 3.6, 9.81
w = 2 * math.pi * f
amp = gamma * g / w**2
def phases(snaps):
    return [round((s.time * f) % 1.0, 6) % 1.0 for s in snaps]
dump = read_lammps_dump("run/export/lammps/dump.lammpstrj")
assert phases(dump) == [0, 0.25, 0.5] * 3 + [0], phases(dump)
vtk = read_pvd("run/export/vtk/particles.pvd")
assert phases(vtk) == [0.1, 0.6] * 2, phases(vtk)
times = [s.time for s in dump]
assert all(b > a for a, b in zip(times, times[1:]))
# The floor at each snapshot's phase (the step's own phase, so to rounding): 1e-9 m, 1e-7 m/s.
for s in dump + vtk:
    assert abs(s.floor_z + amp * math.cos(w * s.time)) < 1e-9, (s.time, s.floor_z)
for s in vtk:
    assert abs(s.floor_vz - amp * w * math.sin(w * s.time)) < 1e-7, (s.time, s.floor_vz)
PY

# Bad lists: one error each, naming the key.
printf '[[export]]\nformat = "vtk"\nphases = [0, 1.2]\n' > bad1.toml
expect_error "export[0].phases (line 3) holds 1.2: a phase ωt/2π is in [0, 1)" plan bad1.toml
printf '[[export]]\nformat = "npy"\nphases = [0.5]\n' > bad2.toml
expect_error "export[0].phases chooses when particle snapshots are taken" plan bad2.toml
printf '[[export]]\nformat = "lammps"\nphases = [0, 0.00001]\n' > bad3.toml
expect_error "export[0].phases: two phases fall on the same step" plan bad3.toml
probes_done
