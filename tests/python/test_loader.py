"""The Python loader (python/vibrobed) against a real run: fields, errors, axes and attributes equal the NPY
files and index.json; fields and a summary.json of different analyses are refused; the NPY export of a subset
holds exactly that subset with its errors; the xarray Dataset
(when xarray is installed) has the same numbers, one dim per axis (lab x and intruder-relative x_rel apart),
physical coordinates, CF units and linked errors, and round-trips through netCDF; the committed
docs/results load; the package pip-installs into a fresh venv; the README's examples run; the run's jackknife
replicas (one J for every field, exported with it) give the quoted error of a linear entry within 15 %; VTK and
LAMMPS snapshots of the same instants agree.

    /usr/bin/python3 tests/python/test_loader.py VIBROBED WORKDIR
"""

import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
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
reference = "ref"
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
# The no-intruder reference of the same bed: n0, k0, p0 (lab x) beside the run's n1, dn1 (x from the intruder).
REF_SCENE = SCENE.split("[[export]]")[0].replace("count = 1", "count = 0").replace('reference = "ref"', "")
HAS_XARRAY = importlib.util.find_spec("xarray") is not None
NETCDF = "netCDF4" if importlib.util.find_spec("netCDF4") else "scipy" if importlib.util.find_spec("scipy") else None
COMMITTED = os.path.join(ROOT, "docs", "results")


def readme_python_blocks():
    """The Python blocks of the README's section on the loader, in order."""
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
        readme = f.read()
    section = readme[readme.index("## Reading the results in Python"):]
    section = section[:section.index("\n## ", 1)]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def run_in_root(code):
    """Runs README code as written, from the repository root; its namespace."""
    here, ns = os.getcwd(), {"__name__": "readme"}
    os.chdir(ROOT)
    try:
        exec(compile(code, "README.md", "exec"), ns)
    finally:
        os.chdir(here)
    return ns


class Loader(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(WORK, ignore_errors=True)
        os.makedirs(WORK)
        scene = os.path.join(WORK, "pyload.toml")
        with open(scene, "w") as f:
            f.write(SCENE)
        ref = os.path.join(WORK, "ref.toml")
        with open(ref, "w") as f:
            f.write(REF_SCENE)
        subprocess.run([BIN, "run", ref, "--out", os.path.join(WORK, "ref"), "-q"], check=True, cwd=WORK)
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
        # The vertical kinetic energy (the quantity table's kz row) loads like any map, and its Δ map is the
        # map less the reference's x-averaged profile at the same slice and height.
        kz1, dkz1, kz0z = run["kz1"], run["dkz1"], run["kz0_z"]
        self.assertEqual((kz1.dims, kz1.units, dkz1.units), (("slice", "z", "x"), "µJ per pixel", "µJ per pixel"))
        np.testing.assert_allclose(dkz1.value, kz1.value - kz0z.value[:, :, None], rtol=0, atol=1e-12)
        self.assertGreater(np.nansum(kz1.value), 0)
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
        full = vibrobed.load_run(self.dir)
        # Values, errors and, where the analysis kept them, the jackknife replicas.
        want = ["index.json"] + [f"{n}{ext}" for n in ("k1", "n1") for ext in (".err.npy", ".npy")
                                 + ((".jack.npy",) if full[n].jack is not None else ())]
        self.assertEqual(sorted(os.listdir(export)), sorted(want))
        sub = vibrobed.load_run(export)
        self.assertEqual(sub.names(), ["k1", "n1"])
        np.testing.assert_array_equal(sub["n1"].error, full["n1"].error)
        if full["n1"].jack is not None:
            np.testing.assert_array_equal(sub["n1"].jack, full["n1"].jack)
            self.assertEqual(sub["n1"].jack_groups, full["n1"].jack_groups)
        self.assertEqual(sub.producer["physics_hash"], full.producer["physics_hash"])

    def test_replicas_of_a_real_run_give_the_quoted_error(self):
        run = vibrobed.load_run(self.dir)
        if all(f.jack is None for f in run):
            self.skipTest("this build's analysis writes no jackknife replicas")
        # Every field of at most 10 000 entries with an error has replicas, one J for all: the run's 4 blocks
        # (12 cycles of 3) and its reference's 4.
        for f in run:
            if f.value.size <= 10000 and f.error is not None:
                self.assertIsNotNone(f.jack, f.name)
                self.assertEqual(f.jack_groups, (4, 4), f.name)
                self.assertEqual(f.jack.shape, (8,) + f.value.shape, f.name)
        self.assertEqual(run.scalars["halo_depth"].jack_groups, (4, 4))
        # A linear entry: the intruder's height at slice 0, one sample per cycle in every block, so the
        # jackknife is the batch-means error the analysis quotes (15 %: the ratio estimator's weights).
        res = vibrobed.jackknife(lambda r: r["intruder_z"].value[0], run)
        quoted = run["intruder_z"].error[0]
        self.assertAlmostEqual(res.value, run["intruder_z"].value[0], places=15)
        self.assertLess(abs(res.error / quoted - 1), 0.15, f"jackknife {res.error} against quoted {quoted}")
        self.assertLess(res.variances[1], 1e-6 * res.variances[0])  # the reference does not enter it
        # A Δ against the reference, a ratio to n̄₀: both runs' blocks enter, and its jackknife is the quoted
        # (propagated) error to first order (within 50 % at 4 blocks; measured 0.96 at x[0], 0.96 … 1.20 over x).
        dn = vibrobed.jackknife(lambda r: r["dband1_rel_mean"].value[0], run)
        self.assertTrue(dn.variances[0] > 0 and dn.variances[1] > 0, dn)
        self.assertLess(abs(dn.error / run["dband1_rel_mean"].error[0] - 1), 0.5, dn)
        if HAS_XARRAY:
            ds = vibrobed.load_dataset(self.dir)
            self.assertEqual(ds.sizes["block"], 8)
            self.assertEqual(ds["intruder_z_jack"].dims, ("block", "slice"))
            self.assertAlmostEqual(vibrobed.jackknife(lambda d: d.intruder_z.isel(slice=0), ds).error, res.error,
                                   places=15)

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

    @unittest.skipUnless(HAS_XARRAY, "xarray is not installed (apt-get install python3-xarray)")
    def test_xarray_dataset_has_the_same_numbers(self):
        ds = vibrobed.load_dataset(self.dir)
        run = vibrobed.load_run(self.dir)
        self.assertEqual(ds["n1"].dims, ("slice", "z", "x_rel"))
        # Per-pixel counts become per m²: the Dataset's values are the file's over pixel_m².
        scale = 1 / run["n1"].attrs["pixel_m"] ** 2
        self.assertEqual(ds["n1"].attrs["vibrobed_scale"], scale)
        np.testing.assert_array_equal(ds["n1"].values, run["n1"].value * scale)
        np.testing.assert_array_equal(ds["n1_error"].values, run["n1"].error * scale)
        np.testing.assert_array_equal(ds["x_rel"].values, run["n1"].coords("x"))
        np.testing.assert_array_equal(ds["intruder_z"].values, run["intruder_z"].value)  # m stays m
        self.assertEqual(ds["n1"].attrs["units"], "m-2")
        self.assertEqual(ds["n1"].attrs["vibrobed_units"], run["n1"].units)
        self.assertEqual(ds.attrs["producer_physics_hash"], self.summary["physics_hash"])
        # The bed's 150 hosts again, from the density in m⁻² times the pixel area in m².
        pixel_area = (ds["x_rel"][1] - ds["x_rel"][0]) * (ds["z"][1] - ds["z"][0])
        np.testing.assert_allclose((ds["n1"] * pixel_area).sum(("z", "x_rel")), 150, rtol=1e-9)

    def test_occupancy_mask_is_the_runs_own_and_marks_only_covered_pixels(self):
        # occupied1 (issue 28 §1): written by the analysis, the same [slice, z, x] as n1, 0 or 1, and set only
        # where the run's density is more than 10 % below the reference n̄₀(z) (what figures, movie underlays and
        # the viewer grey out); the intruder's own pixel at its mean height is among them in some slice.
        run = vibrobed.load_run(self.dir)
        m, n, n0 = run["occupied1"], run["n1"], run["n0_z"]
        self.assertEqual(m.dims, n.dims)
        self.assertEqual(m.value.shape, n.value.shape)
        self.assertTrue(set(np.unique(m.value)) <= {0.0, 1.0})
        self.assertGreater(m.value.sum(), 0)
        occupied = m.value > 0.5
        ratio = n.value / n0.value[:, :, None]
        self.assertTrue(np.all(ratio[occupied] < 0.9), ratio[occupied].max())
        if HAS_XARRAY:
            ds = vibrobed.load_dataset(self.dir)
            self.assertEqual(ds["occupied1"].dims, ds["n1"].dims)
            masked = ds["dn1"].where(ds["occupied1"] == 0)
            self.assertTrue(bool(masked.where(ds["occupied1"] == 1).isnull().all()))  # every masked pixel gone

    @unittest.skipUnless(HAS_XARRAY, "xarray is not installed (apt-get install python3-xarray)")
    def test_fields_on_one_axis_share_one_dim_and_lab_x_never_aliases_relative_x(self):
        ds = vibrobed.load_dataset(self.dir)
        run = vibrobed.load_run(self.dir)
        for name in ("n0", "k0", "p0"):
            self.assertEqual(ds[name].dims, ("slice", "z", "x"), name)
        for name in ("n1", "k1", "dn1", "dk1"):
            self.assertEqual(ds[name].dims, ("slice", "z", "x_rel"), name)
        self.assertEqual((ds.n0 * ds.k0).dims, ("slice", "z", "x"))
        self.assertEqual((ds.dn1 * ds.n1).dims, ("slice", "z", "x_rel"))
        self.assertEqual((ds.n0_z * ds.n0).dims, ("slice", "z", "x"))
        np.testing.assert_array_equal(ds["x"].values, run["n0"].coords("x"))
        self.assertGreaterEqual(ds["x"].values.min(), 0)  # from the bed's left edge
        self.assertLess(ds["x_rel"].values.min(), 0)      # from the intruder's centre
        self.assertNotIn("n0_x", ds.dims)
        # block: the jackknife replicas; lag: the intruder's squared displacement; parity: the period check
        self.assertEqual(set(ds.dims), {"slice", "z", "x", "x_rel", "block", "lag", "parity"})

    @unittest.skipUnless(HAS_XARRAY, "xarray is not installed (apt-get install python3-xarray)")
    def test_physical_coordinates_integer_attributes_and_n_effective(self):
        ds = vibrobed.load_dataset(os.path.join(COMMITTED, "two09"))
        run = vibrobed.load_run(os.path.join(COMMITTED, "two09"))
        np.testing.assert_allclose(ds["phase"].values, np.arange(20) / 20)
        self.assertEqual(ds["slice"].dtype.kind, "i")
        self.assertEqual(ds["force_md"].dims, ("bin", "slice"))
        d = run["force_md"].attrs["intruder_diameter_m"]
        np.testing.assert_allclose(ds["bin_lo_m"].values, np.arange(8) * d)
        np.testing.assert_allclose(ds["bin_hi_m"].values, np.arange(1, 9) * d)
        np.testing.assert_allclose(ds["sep_D"].values, np.arange(8) + 0.5)
        self.assertEqual(ds["bin_lo_m"].attrs["units"], "m")
        # The bin of dn2_b3 is the one whose edges its attributes name.
        b = ds["dn2_b3"].attrs["bin"]
        self.assertIsInstance(b, int)
        self.assertAlmostEqual(float(ds["bin_lo_m"][b]), ds["dn2_b3"].attrs["bin_lo_m"])
        self.assertAlmostEqual(float(ds["bin_hi_m"][b]), ds["dn2_b3"].attrs["bin_hi_m"])
        # separation_time has more bins than the force: its own dim, the same bins' edges.
        self.assertEqual(ds["separation_time"].dims, ("bin_17",))
        np.testing.assert_allclose(ds["bin_17_lo_m"].values[:8], ds["bin_lo_m"].values)
        for key in ("hosts", "intruders", "slices"):
            self.assertIsInstance(ds["force_md"].attrs[key], int, key)
            self.assertIsInstance(run["force_md"].attrs[key], int, key)
        self.assertIsInstance(ds["force_md"].attrs["gamma"], float)
        # n_effective where the error is a block error of single samples; absent (not 0) where it means nothing.
        self.assertGreater(ds["force_md"].attrs["n_effective"], 0)
        self.assertNotIn("n_effective", ds["force_eos"].attrs)
        self.assertIsNone(run["force_eos"].n_effective)

    @unittest.skipUnless(HAS_XARRAY, "xarray is not installed (apt-get install python3-xarray)")
    def test_units_are_cf_spellings_and_errors_are_linked(self):
        cf = re.compile(r"^(1|[A-Za-z]+(-?[0-9]+)?( [A-Za-z]+(-?[0-9]+)?)*)$")
        spellings = {u for u, _ in vibrobed.UNITS.values()}
        # Every committed run folder, the frictional first look's (docs/results/friction/NAME) too.
        committed = [os.path.join(COMMITTED, r) for r in os.listdir(COMMITTED)]
        committed += [os.path.join(COMMITTED, "friction", r) for r in os.listdir(os.path.join(COMMITTED, "friction"))]
        folders = [self.dir, os.path.join(WORK, "ref")] + sorted(
            d for d in committed if os.path.isfile(os.path.join(d, "fields", "index.json")))
        for folder in folders:
            # Every unit the program writes is in the table (a new one must be added there).
            for f in vibrobed.load_run(folder):
                self.assertIn(f.units, vibrobed.UNITS, f"{folder}: {f.name}")
                for a in f.axes:
                    self.assertIn(a[1], vibrobed.UNITS, f"{folder}: {f.name} axis {a[0]}")
            ds = vibrobed.load_dataset(folder)
            for name, v in ds.variables.items():
                self.assertRegex(v.attrs["units"], cf, f"{folder}: {name}")
                self.assertIn(v.attrs["units"], spellings, f"{folder}: {name}")
            for name in ds.data_vars:
                if name.endswith("_error"):
                    self.assertEqual(ds[name].attrs["standard_error_of"], name[:-len("_error")])
                    self.assertIn("standard error", ds[name].attrs["long_name"])
                    self.assertEqual(ds[name].attrs["units"], ds[name[:-len("_error")]].attrs["units"])
                elif name.endswith("_jack"):
                    self.assertEqual(ds[name].attrs["jackknife_of"], name[:-len("_jack")])
                    self.assertEqual(ds[name].attrs["units"], ds[name[:-len("_jack")]].attrs["units"])
                    self.assertEqual(ds[name].dims, ("block",) + ds[name[:-len("_jack")]].dims)
                else:
                    linked = " ".join(n for n in (name + "_error", name + "_jack") if n in ds)
                    self.assertEqual(ds[name].attrs.get("ancillary_variables", ""), linked, f"{folder}: {name}")
        ds = vibrobed.load_dataset(self.dir)
        self.assertEqual(ds["k0"].attrs["units"], "J m-2")
        self.assertEqual(ds["p0"].attrs["units"], "N m-1")  # K per area and the EOS pressure: one dimension
        self.assertEqual(ds["z"].attrs["units"], "m")
        self.assertEqual(ds["slice"].attrs["units"], "1")

    @unittest.skipUnless(HAS_XARRAY and NETCDF, "needs xarray and a netCDF backend (apt-get install python3-netcdf4)")
    def test_netcdf_round_trip(self):
        import xarray as xr
        for folder in (self.dir, os.path.join(COMMITTED, "two09"), os.path.join(COMMITTED, "many09")):
            ds = vibrobed.load_dataset(folder)
            path = os.path.join(WORK, os.path.basename(folder) + ".nc")
            ds.to_netcdf(path, engine="netcdf4" if NETCDF == "netCDF4" else "scipy")
            with xr.open_dataset(path) as back:
                xr.testing.assert_identical(back.load(), ds)
                self.assertEqual([v for v in back.data_vars if v.endswith("_jack")],
                                 [v for v in ds.data_vars if v.endswith("_jack")])
                for name in ds.variables:
                    self.assertEqual(back[name].attrs, ds[name].attrs, f"{folder}: {name}")
                    self.assertEqual(back[name].dims, ds[name].dims, f"{folder}: {name}")

    def test_committed_results_load(self):
        for r in ("two09", "one09"):
            run = vibrobed.load_run(os.path.join(COMMITTED, r))
            self.assertEqual(run[{"two09": "dn2_b3", "one09": "dn1"}[r]].dims, ("slice", "z", "x"))
            if HAS_XARRAY:
                ds = vibrobed.load_dataset(os.path.join(COMMITTED, r))
                self.assertIn("x_rel", ds.dims)
                self.assertNotIn("x", ds.dims)

    def test_pip_installs_into_a_fresh_venv(self):
        try:
            import venv  # noqa: F401
            import ensurepip  # noqa: F401
        except ImportError:
            self.skipTest("python3 -m venv is unavailable (apt-get install python3-venv)")
        env = os.path.join(WORK, "venv")
        shutil.rmtree(env, ignore_errors=True)
        made = subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", env],
                              capture_output=True, text=True)
        if made.returncode != 0:
            self.skipTest(f"python3 -m venv is unavailable (apt-get install python3-venv): {made.stderr.strip()}")
        # A copy of python/: pip builds in the tree it is given, and the source tree stays clean.
        src = os.path.join(WORK, "pkg")
        shutil.rmtree(src, ignore_errors=True)
        shutil.copytree(os.path.join(ROOT, "python"), src, ignore=shutil.ignore_patterns(
            "__pycache__", "build", "*.egg-info"))
        py = os.path.join(env, "bin", "python")
        subprocess.run([py, "-m", "pip", "install", "-q", "--no-build-isolation", "--no-deps", "--no-index", src],
                       check=True, cwd=WORK)
        out = subprocess.run([py, "-c", "import vibrobed, sys; print(vibrobed.__file__); "
                              "print(vibrobed.load_run(sys.argv[1]).names()[0])", self.dir],
                             check=True, cwd=WORK, capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=""))
        where, first = out.stdout.split("\n")[:2]
        self.assertTrue(where.startswith(env), where)
        self.assertEqual(first, vibrobed.load_run(self.dir).names()[0])

    def test_pyproject_version_is_the_program_version(self):
        with open(os.path.join(ROOT, "python", "pyproject.toml")) as f:
            ours = re.search(r'^version = "([^"]+)"', f.read(), re.M).group(1)
        with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
            program = re.search(r"project\(vibrobed VERSION ([0-9.]+)", f.read()).group(1)
        self.assertEqual(ours, program)

    @unittest.skipUnless(importlib.util.find_spec("matplotlib"), "matplotlib is not installed "
                         "(apt-get install python3-matplotlib)")
    def test_readme_example_runs(self):
        # The README's first Python block, run as written from the repository root (Agg: no window).
        code = readme_python_blocks()[0]
        self.assertIn('"docs/results/two09"', code)
        import matplotlib
        matplotlib.use("Agg")
        try:
            ns = run_in_root(code)
        finally:
            import matplotlib.pyplot as plt
            plt.close("all")
        # The colour scale is the bed's, not the covered pixels' (which are several times larger).
        k, dn = ns["k"], ns["dn"]
        self.assertGreater(ns["covered"].sum(), 0)
        self.assertLess(ns["lim"], 0.5 * np.nanmax(abs(dn.value[k])))
        self.assertGreaterEqual(ns["lim"], np.nanpercentile(abs(dn.value[k]), 50))

    def test_readme_jackknife_example_runs(self):
        # The README's second block: the far field of one09 against n̄₀ with its jackknife error. Where the
        # committed run predates the replicas, the same code runs on this test's run (its bed is 7.5 D wide, so
        # its far field starts at 2 D).
        code = readme_python_blocks()[1]
        self.assertIn('"docs/results/one09"', code)
        if vibrobed.load_run(os.path.join(COMMITTED, "one09"))["dband1_rel"].jack is None:
            if vibrobed.load_run(self.dir)["dband1_rel"].jack is None:
                self.skipTest("neither docs/results/one09 nor this test's run has jackknife replicas")
            code = code.replace('"docs/results/one09"', repr(self.dir)).replace("6 * D", "2 * D")
        ns = run_in_root(code)
        res, rel, far = ns["res"], ns["rel"], ns["far"]
        self.assertGreater(far.sum(), 0)
        self.assertAlmostEqual(res.value, float(np.mean(rel.value[:, far])), places=12)
        self.assertTrue(np.isfinite(res.error) and res.error > 0, res)
        self.assertGreater(res.dof, 0)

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
            # The floor at that time, z = −A cos ωt and v = A ω sin ωt (A = Γ g/ω², Γ = 3.6, f = 30 Hz; the
            # phase is the step's within its cycle, so ωt to rounding: 1e-9 m, 1e-7 m/s).
            w = 2 * np.pi * 30.0
            amp = 3.6 * 9.81 / w**2
            self.assertAlmostEqual(a.floor_z, -amp * np.cos(w * a.time), delta=1e-9)
            self.assertAlmostEqual(a.floor_vz, amp * w * np.sin(w * a.time), delta=1e-7)
            self.assertIsNone(b.floor_vz)  # the dump has no place for it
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
