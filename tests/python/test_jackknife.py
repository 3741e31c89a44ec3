"""The loader's jackknife replicas and vibrobed.jackknife on a synthetic run folder written here (numpy), whose
errors are known in closed form: for a mean over B blocks the jackknife is the batch-means error s/√B exactly;
a difference against an independent reference adds the two runs' variances (Welch–Satterthwaite degrees of
freedom); a difference of two entries that share most of their block noise gets the small error of the
difference, not the quadrature sum. Replicas of the wrong shape or count are refused naming the file; a NaN
replica gives a NaN error with a warning; the Dataset's NAME_jack (one `block` dim) round-trips through netCDF.

    /usr/bin/python3 tests/python/test_jackknife.py WORKDIR
"""

import importlib.util
import json
import os
import shutil
import sys
import unittest
import warnings

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import vibrobed  # noqa: E402

WORK = sys.argv[1] if len(sys.argv) > 1 else os.path.join("/tmp", "vb_test_jackknife")
HAS_XARRAY = importlib.util.find_spec("xarray") is not None
NETCDF = "netCDF4" if importlib.util.find_spec("netCDF4") else "scipy" if importlib.util.find_spec("scipy") else None
B_RUN, B_REF = 10, 6       # blocks of the run and of its reference: groups [10, 6], J = 16
SLICES, NX = 4, 6
PIXEL_M = 0.002            # m
GROUPS = [B_RUN, B_REF]


def leave_one_out(blocks):
    """The mean over blocks with each block left out in turn: [B, ...]."""
    b = len(blocks)
    return (blocks.sum(axis=0)[None] - blocks) / (b - 1)


def replicas(run_blocks, ref_blocks, derive):
    """derive(run mean, ref mean) for the full data and for each replica (one block of one run left out)."""
    run_mean, ref_mean = run_blocks.mean(axis=0), ref_blocks.mean(axis=0)
    jack = [derive(m, ref_mean) for m in leave_one_out(run_blocks)] + [derive(run_mean, m)
                                                                       for m in leave_one_out(ref_blocks)]
    return derive(run_mean, ref_mean), np.array(jack)


def axes(*names):
    sizes = {"slice": SLICES, "x": NX, "z": 3}
    return [{"name": n, "unit": "" if n == "slice" else "m", "coords": list(np.arange(sizes[n]) * 0.002 + 0.001),
             "origin": "the intruder's centre" if n == "x" else ""} for n in names]


def write_field(fdir, entries, name, value, error, names, units="", jack=None, groups=GROUPS, attrs=None):
    np.save(os.path.join(fdir, name + ".npy"), value)
    np.save(os.path.join(fdir, name + ".err.npy"), error)
    e = {"name": name, "label": name, "units": units, "file": name + ".npy", "error_file": name + ".err.npy",
         "shape": list(value.shape), "axes": axes(*names), "samples": 100.0, "n_effective": 50.0,
         "attrs": attrs or {}}
    if jack is not None:
        np.save(os.path.join(fdir, name + ".jack.npy"), jack)
        e["jackknife"] = {"file": name + ".jack.npy", "groups": [float(g) for g in groups]}
    entries.append(e)


class Synthetic:
    """A run folder of block means: n (the run only), dn (the run against its reference), big (a map without
    replicas), hole (one replica NaN at one entry), and the scalar m (the mean of n over every entry)."""

    def __init__(self, folder, seed=7):
        rng = np.random.default_rng(seed)
        # Each block's noise: a part every entry shares (sd 1) and a part of its own (sd 0.1), so neighbouring
        # entries are strongly correlated.
        shared = rng.normal(0, 1.0, (B_RUN, 1, 1))
        self.run_blocks = 5.0 + shared + rng.normal(0, 0.1, (B_RUN, SLICES, NX))
        self.ref_blocks = 5.0 + rng.normal(0, 0.3, (B_REF, SLICES, NX))
        fdir = os.path.join(folder, "fields")
        shutil.rmtree(folder, ignore_errors=True)
        os.makedirs(fdir)
        entries = []
        self.n, n_jack = replicas(self.run_blocks, self.ref_blocks, lambda a, r: a)
        self.dn, dn_jack = replicas(self.run_blocks, self.ref_blocks, lambda a, r: a - r)
        self.n_error = self.run_blocks.std(axis=0, ddof=1) / np.sqrt(B_RUN)
        dn_error = np.hypot(self.n_error, self.ref_blocks.std(axis=0, ddof=1) / np.sqrt(B_REF))
        write_field(fdir, entries, "n", self.n, self.n_error, ("slice", "x"), "hosts per pixel", n_jack,
                    attrs={"pixel_m": PIXEL_M})
        write_field(fdir, entries, "dn", self.dn, dn_error, ("slice", "x"), "", dn_jack)
        write_field(fdir, entries, "big", np.ones((SLICES, 3, NX)), np.ones((SLICES, 3, NX)), ("slice", "z", "x"))
        hole_jack = n_jack.copy()
        hole_jack[3, 0, 0] = np.nan  # entry (0, 0) cannot be formed without the run's 4th block
        write_field(fdir, entries, "hole", self.n, self.n_error, ("slice", "x"), "", hole_jack)
        m, m_jack = replicas(self.run_blocks, self.ref_blocks, lambda a, r: a.mean())
        self.m_blocks = self.run_blocks.mean(axis=(1, 2))
        about = {"fields_hash": "0123456789abcdef", "cycles": 30,
                 "conventions": {"block_cycles": 3, "error": "one-sigma standard error", "pixel_m": PIXEL_M}}
        with open(os.path.join(fdir, "index.json"), "w") as f:
            json.dump({"about": about, "fields": entries}, f)
        scalars = {
            "m": {"value": m, "error": self.m_blocks.std(ddof=1) / np.sqrt(B_RUN), "unit": "", "samples": 30.0,
                  "n_effective": 10.0, "jackknife": list(m_jack), "jackknife_groups": GROUPS},
            "blocks": {"value": 10.0, "error": 0.0, "unit": "", "samples": 10.0, "n_effective": 0.0},
            "gap": {"value": None, "error": None, "unit": "m", "samples": 0.0, "n_effective": 0.0,
                    "jackknife": [None] * 16, "jackknife_groups": GROUPS},
        }
        with open(os.path.join(folder, "summary.json"), "w") as f:
            json.dump({"stats": {"fields_hash": about["fields_hash"], "scalars": scalars}}, f)


def edit(folder, name, change):
    """Rewrites a copy's index.json (change(doc)) or summary.json (name = "summary.json")."""
    path = os.path.join(folder, name)
    with open(path) as f:
        doc = json.load(f)
    change(doc)
    with open(path, "w") as f:
        json.dump(doc, f)


def entry(doc, name):
    return next(e for e in doc["fields"] if e["name"] == name)


class Replicas(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = os.path.join(WORK, "synthetic")
        cls.data = Synthetic(cls.dir)
        cls.syn = vibrobed.load_run(cls.dir)

    def copy(self, name):
        path = os.path.join(WORK, name)
        shutil.rmtree(path, ignore_errors=True)
        shutil.copytree(self.dir, path)
        return path

    def test_load_run_reads_replicas_and_scalars(self):
        n = self.syn["n"]
        self.assertEqual(n.jack.shape, (16, SLICES, NX))
        self.assertEqual(n.jack_groups, (10, 6))
        self.assertTrue(all(isinstance(g, int) for g in n.jack_groups))
        self.assertIsNone(self.syn["big"].jack)
        self.assertEqual(self.syn["big"].jack_groups, ())
        m = self.syn.scalars["m"]
        self.assertEqual(m.jack.shape, (16,))
        self.assertEqual(m.jack_groups, (10, 6))
        self.assertIsNone(self.syn.scalars["blocks"].jack)
        self.assertTrue(np.isnan(self.syn.scalars["gap"].value) and np.all(np.isnan(self.syn.scalars["gap"].jack)))
        with self.assertRaisesRegex(KeyError, "stats.scalars has no 'nope'; it has: blocks, gap, m"):
            self.syn.scalars["nope"]
        # An export folder (index.json beside the arrays) has no summary: no scalars.
        export = os.path.join(self.copy("export"), "fields")
        self.assertEqual(dict(vibrobed.load_run(export).scalars), {})
        self.assertEqual(vibrobed.load_run(export)["dn"].jack_groups, (10, 6))

    def test_mean_of_blocks_is_the_batch_means_error(self):
        # q = one entry of n: the jackknife of a mean over B blocks is s/√B exactly, with B − 1 dof (the
        # reference's replicas leave n unchanged: its group adds nothing).
        res = vibrobed.jackknife(lambda r: r["n"].value[1, 2], self.syn)
        s = self.data.run_blocks[:, 1, 2].std(ddof=1)
        self.assertAlmostEqual(res.value, self.data.n[1, 2], places=14)
        np.testing.assert_allclose(res.error, s / np.sqrt(B_RUN), rtol=1e-10)
        np.testing.assert_allclose(res.dof, B_RUN - 1, rtol=1e-9)
        self.assertEqual(res.groups, (10, 6))
        self.assertLess(res.variances[1], 1e-25)
        value, error, dof = res
        self.assertEqual((value, error, dof), (res.value, res.error, res.dof))
        # Entry by entry it is the quoted batch-means error; a Field alone gives the same.
        whole = vibrobed.jackknife(lambda r: r["n"].value, self.syn)
        np.testing.assert_allclose(whole.error, self.data.n_error, rtol=1e-10)
        alone = vibrobed.jackknife(lambda f: f.value[1, 2], self.syn["n"])
        self.assertAlmostEqual(alone.error, res.error, places=15)
        scalar = vibrobed.jackknife(lambda r: r.scalars["m"].value, self.syn)
        np.testing.assert_allclose(scalar.error, self.data.m_blocks.std(ddof=1) / np.sqrt(B_RUN), rtol=1e-10)

    def test_independent_runs_variances_add_with_welch_satterthwaite_dof(self):
        res = vibrobed.jackknife(lambda r: r["dn"].value[:, 4], self.syn)  # four slices at once
        v1 = self.data.run_blocks[:, :, 4].var(axis=0, ddof=1) / B_RUN
        v2 = self.data.ref_blocks[:, :, 4].var(axis=0, ddof=1) / B_REF
        self.assertEqual(res.error.shape, (SLICES,))
        np.testing.assert_allclose(res.error, np.sqrt(v1 + v2), rtol=1e-10)
        np.testing.assert_allclose(res.variances[0], v1, rtol=1e-10)
        np.testing.assert_allclose(res.variances[1], v2, rtol=1e-10)
        np.testing.assert_allclose(res.dof, (v1 + v2) ** 2 / (v1 ** 2 / (B_RUN - 1) + v2 ** 2 / (B_REF - 1)),
                                   rtol=1e-10)
        self.assertTrue(np.all((res.dof > min(B_RUN, B_REF) - 1) & (res.dof < B_RUN + B_REF - 2)))

    def test_difference_of_correlated_entries_gets_its_own_small_error(self):
        # Neighbouring entries share the block noise (sd 1 against 0.1 of their own): their difference's error
        # is the spread of the blocks' difference, about 0.14/√10, far below the quadrature sum (≈ 0.45).
        res = vibrobed.jackknife(lambda r: r["n"].value[2, 1] - r["n"].value[2, 3], self.syn)
        diff = self.data.run_blocks[:, 2, 1] - self.data.run_blocks[:, 2, 3]
        np.testing.assert_allclose(res.error, diff.std(ddof=1) / np.sqrt(B_RUN), rtol=1e-10)
        quadrature = np.hypot(self.data.n_error[2, 1], self.data.n_error[2, 3])
        self.assertLess(res.error, 0.3 * quadrature)

    def test_nan_replica_gives_nan_error_with_a_warning(self):
        with self.assertWarnsRegex(vibrobed.JackknifeNaNWarning, "1 of 24 entries .* NaN in 1 of the 16 replicas"):
            res = vibrobed.jackknife(lambda r: r["hole"].value, self.syn)
        self.assertTrue(np.isnan(res.error[0, 0]))
        self.assertEqual(int(np.isnan(res.error).sum()), 1)
        np.testing.assert_allclose(res.error[1:], self.data.n_error[1:], rtol=1e-10)
        with self.assertWarns(vibrobed.JackknifeNaNWarning):
            self.assertTrue(np.isnan(vibrobed.jackknife(lambda r: r["hole"].value.mean(), self.syn).error))
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a NaN quantity (its full value NaN too) needs no warning
            self.assertTrue(np.isnan(vibrobed.jackknife(lambda r: r.scalars["gap"].value, self.syn).error))

    def test_fields_without_replicas_are_named_not_silently_fixed(self):
        with self.assertRaisesRegex(KeyError, "big has no replicas"):
            vibrobed.jackknife(lambda r: r["big"].value.sum(), self.syn)
        with self.assertRaisesRegex(KeyError, "scalar blocks has no replicas"):
            vibrobed.jackknife(lambda r: r.scalars["blocks"].value, self.syn)
        with self.assertRaisesRegex(ValueError, "no jackknife replicas"):
            vibrobed.jackknife(lambda f: f.value.sum(), self.syn["big"])
        with self.assertRaisesRegex(ValueError, "one quantity of one shape"):
            calls = []
            vibrobed.jackknife(lambda r: calls.append(0) or np.zeros(len(calls)), self.syn)
        with self.assertRaisesRegex(TypeError, "give a vibrobed Run"):
            vibrobed.jackknife(lambda r: 0, {"n": 1})

    def test_replicas_that_disagree_with_index_json_are_refused_naming_the_file(self):
        def refused(name, change, pattern, error=ValueError, file="index.json"):
            folder = self.copy(name)
            edit(folder, os.path.join("fields", file) if file == "index.json" else file, change)
            with self.assertRaisesRegex(error, pattern):
                vibrobed.load_run(folder)
        refused("sum", lambda d: entry(d, "dn").update(jackknife={"file": "dn.jack.npy", "groups": [10, 5]}),
                r"dn\.jack\.npy: shape \(16, 4, 6\) is not .* \(15, 4, 6\) .*J = 15, the sum of groups \[10, 5\]"
                r".*vibrobed analyze")
        refused("half", lambda d: entry(d, "dn").update(jackknife={"file": "dn.jack.npy", "groups": [10, 5.5]}),
                r"field dn: jackknife groups \[10, 5\.5\] are not a list of whole numbers of at least 2")
        refused("one", lambda d: entry(d, "dn").update(jackknife={"file": "dn.jack.npy", "groups": [15, 1]}),
                r"field dn: jackknife groups \[15, 1\]")
        refused("nofile", lambda d: entry(d, "dn").update(jackknife={"groups": [10, 6]}),
                r"field dn: \"jackknife\" is .* not \{\"file\"")
        refused("gone", lambda d: entry(d, "dn").update(jackknife={"file": "gone.jack.npy", "groups": [10, 6]}),
                r"gone\.jack\.npy: the jackknife replicas of dn .* missing", FileNotFoundError)
        refused("scalar", lambda d: d["stats"]["scalars"]["m"].update(jackknife_groups=[10, 7]),
                r"summary\.json, stats\.scalars\.m: jackknife has 16 values, not J = 17", file="summary.json")
        refused("scalargroups", lambda d: d["stats"]["scalars"]["m"].pop("jackknife_groups"),
                r"stats\.scalars\.m: jackknife groups None", file="summary.json")
        # A replica file of another shape than the field.
        folder = self.copy("shape")
        np.save(os.path.join(folder, "fields", "n.jack.npy"), np.zeros((16, SLICES, NX + 1)))
        with self.assertRaisesRegex(ValueError, r"n\.jack\.npy: shape \(16, 4, 7\) is not .* \(16, 4, 6\)"):
            vibrobed.load_run(folder)

    @unittest.skipUnless(HAS_XARRAY, "xarray is not installed (apt-get install python3-xarray)")
    def test_dataset_has_one_block_dim_and_the_helper_agrees(self):
        ds = vibrobed.load_dataset(self.dir)
        self.assertEqual(ds["n_jack"].dims, ("block", "slice", "x_rel"))
        self.assertEqual(ds["dn_jack"].dims, ("block", "slice", "x_rel"))
        self.assertEqual(ds.sizes["block"], 16)
        self.assertNotIn("big_jack", ds)
        np.testing.assert_array_equal(ds["block_group"].values, [0] * 10 + [1] * 6)
        np.testing.assert_array_equal(ds["block_within"].values, list(range(10)) + list(range(6)))
        self.assertEqual(ds["n"].attrs["ancillary_variables"], "n_error n_jack")
        self.assertEqual(ds["big"].attrs["ancillary_variables"], "big_error")
        jack = ds["n_jack"].attrs
        self.assertEqual((jack["jackknife_of"], jack["jackknife_groups"]), ("n", "10 6"))
        self.assertIn("one block of one independent run left out", jack["meaning"])
        # Scaled as the values (hosts per pixel → m⁻²).
        scale = 1 / PIXEL_M ** 2
        self.assertEqual((jack["units"], jack["vibrobed_scale"]), ("m-2", scale))
        np.testing.assert_array_equal(ds["n_jack"].values, self.syn["n"].jack * scale)
        res = vibrobed.jackknife(lambda d: d.n.isel(slice=1, x_rel=2) - d.dn.isel(slice=1, x_rel=2) * scale, ds)
        ref = vibrobed.jackknife(lambda r: (r["n"].value[1, 2] - r["dn"].value[1, 2]) * scale, self.syn)
        np.testing.assert_allclose([res.value, res.error, res.dof], [ref.value, ref.error, ref.dof], rtol=1e-10)
        # fn sees a Dataset without the block dims; what it keeps of each profile keeps its dims.
        prof = vibrobed.jackknife(lambda d: d.dn.mean("slice"), ds)
        self.assertEqual(prof.error.dims, ("x_rel",))
        np.testing.assert_allclose(prof.error.values, vibrobed.jackknife(lambda r: r["dn"].value.mean(0),
                                                                         self.syn).error, rtol=1e-10)
        with self.assertRaisesRegex(KeyError, "big has no replicas"):
            vibrobed.jackknife(lambda d: d.big.sum(), ds)
        with self.assertRaisesRegex(KeyError, "big has no replicas"):
            vibrobed.jackknife(lambda d: d["big"].sum(), ds)

    @unittest.skipUnless(HAS_XARRAY, "xarray is not installed (apt-get install python3-xarray)")
    def test_a_field_axis_named_block_keeps_its_name(self):
        # A per-block series (an axis "block" of its own) is not the replicas: they move to block_16.
        folder = self.copy("blockaxis")
        np.save(os.path.join(folder, "fields", "series.npy"), np.arange(3.0))

        def add(doc):
            doc["fields"].append({"name": "series", "file": "series.npy", "shape": [3], "units": "",
                                  "axes": [{"name": "block", "unit": "", "coords": [0, 1, 2]}]})
        edit(folder, os.path.join("fields", "index.json"), add)
        ds = vibrobed.load_dataset(folder)
        self.assertEqual(ds["series"].dims, ("block",))
        self.assertEqual(ds["n_jack"].dims, ("block_16", "slice", "x_rel"))
        with self.assertRaisesRegex(ValueError, "no replica dim 'block' \\(with coordinate block_group\\)"):
            vibrobed.jackknife(lambda d: d.dn.mean(), ds)
        res = vibrobed.jackknife(lambda d: d.dn.mean(), ds, dim="block_16")
        self.assertAlmostEqual(res.error, vibrobed.jackknife(lambda r: r["dn"].value.mean(), self.syn).error, 15)
        with self.assertRaisesRegex(KeyError, "series has no replicas"):
            vibrobed.jackknife(lambda d: d.series.sum(), ds, dim="block_16")

    @unittest.skipUnless(HAS_XARRAY and NETCDF, "needs xarray and a netCDF backend (apt-get install python3-netcdf4)")
    def test_netcdf_round_trip_keeps_the_replicas(self):
        import xarray as xr
        ds = vibrobed.load_dataset(self.dir)
        path = os.path.join(WORK, "synthetic.nc")
        ds.to_netcdf(path, engine="netcdf4" if NETCDF == "netCDF4" else "scipy")
        with xr.open_dataset(path) as back:
            back = back.load()
        xr.testing.assert_identical(back, ds)
        for name in ("n_jack", "block", "block_group", "n"):
            self.assertEqual(back[name].attrs, ds[name].attrs, name)
        a = vibrobed.jackknife(lambda d: d.dn.isel(x_rel=0).mean(), back)
        b = vibrobed.jackknife(lambda d: d.dn.isel(x_rel=0).mean(), ds)
        self.assertEqual((a.value, a.error, a.dof), (b.value, b.error, b.dof))


if __name__ == "__main__":
    os.makedirs(WORK, exist_ok=True)
    unittest.main(argv=sys.argv[:1], verbosity=2)
