"""The Python loader (python/vibrobed) against a real run: fields, errors, axes and attributes equal the NPY
files and index.json; fields and a summary.json of different analyses are refused; the NPY export of a subset
holds exactly that subset with its errors; the xarray Dataset
(when xarray is installed) has the same numbers; VTK and LAMMPS snapshots of the same instants agree.

    /usr/bin/python3 tests/python/test_loader.py VIBROBED WORKDIR
"""

import importlib.util
import json
import os
import shutil
import subprocess
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import vibrobed  # noqa: E402

BIN, WORK = sys.argv[1], sys.argv[2]
SCENE = """
[scene]
name = "pyload"
[bed]
hosts = 150
width = 0.03
[intruders]
count = 1
diameter = 0.004
[run]
settle_seconds = 0.05
settle_cycles = 2
cycles = 12
seed = 3
[stats]
enabled = true
block_cycles = 3
[[export]]
format = "npy"
fields = ["n1", "k1"]
[[export]]
format = "vtk"
seconds = 0.05
rate = 600
[[export]]
format = "lammps"
seconds = 0.05
rate = 600
"""


class Loader(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(WORK, ignore_errors=True)
        os.makedirs(WORK)
        scene = os.path.join(WORK, "pyload.toml")
        with open(scene, "w") as f:
            f.write(SCENE)
        cls.dir = os.path.join(WORK, "run")
        subprocess.run([BIN, "run", scene, "--out", cls.dir, "-q"], check=True, cwd=WORK)
        with open(os.path.join(cls.dir, "summary.json")) as f:
            cls.summary = json.load(f)

    def test_fields_equal_the_files_and_describe_themselves(self):
        run = vibrobed.load_run(self.dir)
        with open(os.path.join(self.dir, "fields", "index.json")) as f:
            index = json.load(f)
        self.assertEqual(sorted(e["name"] for e in index["fields"]), run.names())
        for e in index["fields"]:
            f = run[e["name"]]
            np.testing.assert_array_equal(f.value, np.load(os.path.join(self.dir, "fields", e["file"])))
            self.assertEqual(f.value.shape, tuple(len(a[2]) for a in f.axes))
            if "error_file" in e:
                self.assertEqual(f.error.shape, f.value.shape)
        n1 = run["n1"]
        self.assertEqual(n1.dims, ("slice", "z", "x"))
        self.assertIn("intruder", dict((a[0], a[3]) for a in n1.axes)["x"])
        self.assertIn("−A", dict((a[0], a[3]) for a in n1.axes)["z"])
        # Mass conservation as an independent check: the hosts counted per sample are the bed's hosts (all
        # inside the grid, none above it), so n1 summed over a slice's pixels is 150.
        total = np.nansum(n1.value, axis=(1, 2))
        np.testing.assert_allclose(total, 150, rtol=0, atol=1e-9)
        # What produced it and what the numbers mean.
        self.assertEqual(run.producer["physics_hash"], self.summary["physics_hash"])
        self.assertEqual(run.producer["physics_hash"], self.summary["producer"]["physics_hash"])
        self.assertTrue(run.producer["version"] and run.producer["commit"])
        self.assertIn("[bed]", run.producer["scene_toml"])
        self.assertEqual(run.conventions["block_cycles"], 3)
        self.assertIn("standard error", run.conventions["error"])
        for key in ("samples", "n_effective", "axes"):
            self.assertIn(key, run.conventions)

    def test_npy_export_holds_exactly_the_subset_with_errors(self):
        export = os.path.join(self.dir, "export", "npy")
        self.assertEqual(sorted(os.listdir(export)), ["index.json", "k1.err.npy", "k1.npy", "n1.err.npy", "n1.npy"])
        sub = vibrobed.load_run(export)
        self.assertEqual(sub.names(), ["k1", "n1"])
        full = vibrobed.load_run(self.dir)
        np.testing.assert_array_equal(sub["n1"].error, full["n1"].error)
        self.assertEqual(sub.producer["physics_hash"], full.producer["physics_hash"])

    def test_fields_of_another_analysis_than_the_summary_are_refused(self):
        # A writer stopped between the fields' swap and summary.json leaves a pair naming different analyses.
        copy = os.path.join(WORK, "mismatch")
        shutil.rmtree(copy, ignore_errors=True)
        shutil.copytree(self.dir, copy)
        self.assertEqual(self.summary["stats"]["fields_hash"], vibrobed.load_run(copy).about["fields_hash"])
        summary = dict(self.summary, stats=dict(self.summary["stats"], fields_hash="0000000000000000"))
        with open(os.path.join(copy, "summary.json"), "w") as f:
            json.dump(summary, f)
        with self.assertRaisesRegex(vibrobed.InconsistentRun, "different analyses.*vibrobed analyze"):
            vibrobed.load_run(copy)
        del summary["stats"]  # a periodic checkpoint's summary: no analysis
        with open(os.path.join(copy, "summary.json"), "w") as f:
            json.dump(summary, f)
        with self.assertRaisesRegex(vibrobed.InconsistentRun, "does not describe the fields"):
            vibrobed.load_run(copy)
        os.remove(os.path.join(copy, "summary.json"))
        with self.assertRaisesRegex(vibrobed.InconsistentRun, "no summary.json"):
            vibrobed.load_run(copy)
        # An export folder has no summary: read as it is.
        self.assertEqual(vibrobed.load_run(os.path.join(copy, "export", "npy")).names(), ["k1", "n1"])

    def test_no_absolute_paths_in_outputs(self):
        for name in ("summary.json", os.path.join("fields", "index.json")):
            with open(os.path.join(self.dir, name)) as f:
                text = f.read()
            self.assertNotIn(os.path.abspath(WORK), text, name)

    @unittest.skipUnless(importlib.util.find_spec("xarray"), "xarray is not installed")
    def test_xarray_dataset_has_the_same_numbers(self):
        ds = vibrobed.load_dataset(self.dir)
        run = vibrobed.load_run(self.dir)
        self.assertEqual(ds["n1"].dims, ("slice", "z", "x"))
        np.testing.assert_array_equal(ds["n1"].values, run["n1"].value)
        np.testing.assert_array_equal(ds["n1_error"].values, run["n1"].error)
        np.testing.assert_array_equal(ds["x"].values, run["n1"].coords("x"))
        self.assertEqual(ds["n1"].attrs["units"], run["n1"].units)
        self.assertEqual(ds.attrs["producer_physics_hash"], self.summary["physics_hash"])

    def test_vtk_and_lammps_snapshots_agree(self):
        vtk = vibrobed.read_pvd(os.path.join(self.dir, "export", "vtk", "particles.pvd"))
        lmp = vibrobed.read_lammps_dump(os.path.join(self.dir, "export", "lammps", "dump.lammpstrj"))
        self.assertGreater(len(vtk), 10)
        self.assertEqual(len(vtk), len(lmp))
        times = [s.time for s in vtk]
        self.assertTrue(all(b > a for a, b in zip(times, times[1:])))
        for a, b in zip(vtk, lmp):
            # One time origin (the drive's start) and the same drive step in both formats; ids 1 … n.
            self.assertEqual(a.time, b.time)
            self.assertEqual(a.step, b.step)
            np.testing.assert_array_equal(a.ids, b.ids)
            self.assertAlmostEqual(a.floor_z, b.box[1][0], places=15)
            self.assertEqual(a.floor_z, b.floor_z)
            self.assertEqual(b.units, "si")
            # The force of that step, m·a: every particle feels something (at least its weight), finite.
            self.assertEqual(len(b.fx), len(b))
            self.assertTrue(np.all(np.isfinite(b.fx)) and np.all(np.isfinite(b.fz)))
            self.assertTrue(np.all((b.fx != 0) | (b.fz != 0)))
            self.assertEqual(len(a), self.summary["particles"])
            self.assertEqual(int(np.sum(a.species == 1)), 1)
            np.testing.assert_array_equal(a.species, b.species)
            np.testing.assert_allclose(a.x, b.x, rtol=1e-8, atol=1e-12)
            np.testing.assert_allclose(a.z, b.z, rtol=1e-8, atol=1e-12)
            np.testing.assert_allclose(a.vz, b.vz, rtol=1e-8, atol=1e-12)
            self.assertTrue(np.all((a.x >= 0) & (a.x <= 0.03)))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
