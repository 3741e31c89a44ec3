"""A run folder's analysed fields: DIR/fields/index.json and the NPY arrays it names (src/io/npy.cpp)."""

import json
import os

import numpy as np


class Field:
    """One analysed result: value and standard error arrays of the same shape, with named axes.

    axes: list of (name, unit, coords, origin); origin says what the coordinate is measured from.
    samples, n_effective: what index.json's "about" → "conventions" says they mean.
    """

    def __init__(self, name, label, units, value, error, axes, samples, n_effective, attrs):
        self.name = name
        self.label = label
        self.units = units
        self.value = value
        self.error = error
        self.axes = axes
        self.samples = samples
        self.n_effective = n_effective
        self.attrs = attrs

    @property
    def dims(self):
        return tuple(a[0] for a in self.axes)

    def coords(self, axis):
        """The coordinates of the axis named `axis` (numpy array)."""
        for name, _unit, coords, _origin in self.axes:
            if name == axis:
                return coords
        raise KeyError(f"field {self.name} has no axis {axis!r} (axes: {', '.join(self.dims)})")

    def __repr__(self):
        shape = "×".join(str(n) for n in self.value.shape)
        return f"Field({self.name!r}, {self.label!r} [{self.units}], {shape} over {', '.join(self.dims)})"


class Run:
    """The fields of one run folder, by name, with what produced them (`producer`) and what their errors,
    samples and axes mean (`conventions`), as index.json records them."""

    def __init__(self, folder, fields, about):
        self.folder = folder
        self.fields = fields
        self.about = about
        self.producer = about.get("producer", {})
        self.conventions = about.get("conventions", {})

    def __getitem__(self, name):
        try:
            return self.fields[name]
        except KeyError:
            raise KeyError(f"{self.folder} has no field {name!r}; it has: {', '.join(sorted(self.fields))}") from None

    def __contains__(self, name):
        return name in self.fields

    def __iter__(self):
        return iter(self.fields.values())

    def names(self):
        return sorted(self.fields)


def _fields_dir(folder):
    # A run folder (DIR/fields/index.json) or an export folder (index.json beside the arrays).
    for d in (os.path.join(folder, "fields"), folder):
        if os.path.isfile(os.path.join(d, "index.json")):
            return d
    # Where the writer's swap is two renames, one stopped between them leaves the old set aside, none in place.
    aside = [n for n in os.listdir(folder) if n.startswith("fields.old.tmp.")] if os.path.isdir(folder) else []
    if aside:
        raise InconsistentRun(f"{folder}/fields is missing: a writer was stopped while swapping in new fields (the old "
                              f"set is {os.path.join(folder, aside[0])}); nothing was read: `vibrobed run --resume "
                              f"--out {folder}` finishes a run that was stopped, `vibrobed analyze {folder}` rewrites "
                              f"both from its saved statistics")
    raise FileNotFoundError(f"{folder} has no fields/index.json: run the scene with statistics first (vibrobed run)")


class InconsistentRun(ValueError):
    """A run folder whose fields/ and summary.json are from different analyses (a writer was stopped between
    the two): nothing of it is read. `vibrobed analyze DIR` rewrites both."""


def _check_summary(folder, about):
    # index.json's "about" names the analysis that wrote the fields ("fields_hash", "cycles"); summary.json's
    # "stats" names the same one (src/io/npy.cpp, check_fields_match_summary).
    if "fields_hash" not in about:
        return  # fields written before the pair was recorded, or not by a run's analysis
    ident, cycles = about["fields_hash"], about.get("cycles")
    repair = (f"; nothing was read: `vibrobed run --resume --out {folder}` finishes a run that was stopped, "
              f"`vibrobed analyze {folder}` rewrites both from its saved statistics")
    path = os.path.join(folder, "summary.json")
    if not os.path.isfile(path):
        raise InconsistentRun(f"{folder}/fields (analysis {ident}, {cycles} cycles) has no summary.json beside it: "
                              f"the writer was stopped between the two{repair}")
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except ValueError as e:
        raise InconsistentRun(f"{path} is not valid JSON ({e}){repair}") from None
    stats = summary.get("stats") if isinstance(summary, dict) else None
    if not isinstance(stats, dict) or "fields_hash" not in stats:
        raise InconsistentRun(f"{path} does not describe the fields in {folder}/fields (analysis {ident}, {cycles} "
                              f"cycles): it was written by a run in progress or stopped before its analysis{repair}")
    if stats["fields_hash"] != ident:
        theirs = stats.get("scalars", {}).get("cycles", {}).get("value")
        raise InconsistentRun(f"{folder}/fields (analysis {ident}, {cycles} cycles) and {path} (analysis "
                              f"{stats['fields_hash']}, {theirs} cycles) are from different analyses: a writer was "
                              f"stopped between the two{repair}")


def load_run(folder):
    """Loads every field of a run folder (or of an NPY export folder) with its error, axes and attributes.

    A run folder's fields must be the analysis its summary.json names (index.json "about" → "fields_hash"
    against summary.json "stats" → "fields_hash"): a pair that disagrees, left by a writer stopped between the
    two, raises InconsistentRun (a ValueError) naming the repair, `vibrobed analyze DIR`."""
    fdir = _fields_dir(folder)
    with open(os.path.join(fdir, "index.json"), encoding="utf-8") as f:
        doc = json.load(f)
    if fdir != folder and isinstance(doc, dict):
        _check_summary(folder, doc.get("about", {}))
    # Version 1 was the bare list of fields; version 2 is {"about": ..., "fields": [...]}.
    entries, about = (doc, {}) if isinstance(doc, list) else (doc["fields"], doc.get("about", {}))
    fields = {}
    for e in entries:
        value = np.load(os.path.join(fdir, e["file"]))
        shape = tuple(e["shape"])
        if value.shape != shape:
            raise ValueError(f"{e['file']}: shape {value.shape} differs from index.json's {shape}")
        error = None
        if "error_file" in e:
            error = np.load(os.path.join(fdir, e["error_file"]))
            if error.shape != shape:
                raise ValueError(f"{e['error_file']}: shape {error.shape} differs from index.json's {shape}")
        axes = [(a["name"], a.get("unit", ""), np.asarray(a["coords"], dtype=float), a.get("origin", ""))
                for a in e["axes"]]
        attrs = {k: (np.nan if v is None else v) for k, v in e.get("attrs", {}).items()}
        fields[e["name"]] = Field(e["name"], e.get("label", e["name"]), e.get("units", ""), value, error, axes,
                                  e.get("samples", 0.0), e.get("n_effective", 0.0), attrs)
    return Run(folder, fields, about)


def load_dataset(folder, names=None):
    """The fields of a run as an xarray.Dataset: each field a variable NAME with NAME_error beside it, dims and
    coords from its axes (fields whose axes have the same name but other coordinates get dims NAME_AXIS), units,
    labels, samples, n_effective and attributes as attrs, and what produced them in the Dataset's attrs."""
    try:
        import xarray as xr
    except ImportError as e:
        raise ImportError("load_dataset needs xarray (Debian: apt-get install python3-xarray); "
                          "load_run gives the same fields as numpy arrays") from e
    run = load_run(folder)
    chosen = [run[n] for n in names] if names else list(run)
    # An axis name keeps its plain dim for the coordinates most fields share (the maps' x, z, slice); fields
    # whose axis of that name has other coordinates get a dim of their own, NAME_AXIS.
    counts = {}
    for f in chosen:
        for name, _unit, c, _origin in f.axes:
            key = (name, c.tobytes())
            counts[key] = counts.get(key, 0) + 1
    plain = {}
    for (name, cb), n in sorted(counts.items(), key=lambda kv: -kv[1]):
        plain.setdefault(name, cb)
    coords, variables = {}, {}
    for f in chosen:
        dims = []
        for name, unit, c, origin in f.axes:
            dim = name if plain[name] == c.tobytes() else f"{f.name}_{name}"
            coords[dim] = ((dim,), c, {"units": unit, "origin": origin})
            dims.append(dim)
        attrs = {"label": f.label, "units": f.units, "samples": f.samples, "n_effective": f.n_effective, **f.attrs}
        variables[f.name] = (dims, f.value, attrs)
        if f.error is not None:
            variables[f.name + "_error"] = (dims, f.error, {"units": f.units, "meaning":
                                                            run.conventions.get("error", "standard error")})
    ds_attrs = {"folder": folder}
    for k, v in run.producer.items():
        if v is not None:
            ds_attrs[f"producer_{k}"] = v
    for k in ("block_cycles", "block_seconds", "error", "samples", "n_effective"):
        if k in run.conventions:
            ds_attrs[f"conventions_{k}"] = run.conventions[k]
    return xr.Dataset({k: v for k, v in variables.items()},
                      coords={k: (d, c, a) for k, (d, c, a) in coords.items()}, attrs=ds_attrs)
