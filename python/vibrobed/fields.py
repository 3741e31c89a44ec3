"""A run folder's analysed fields: DIR/fields/index.json and the NPY arrays it names (src/io/npy.cpp)."""

import json
import os

import numpy as np


class Field:
    """One analysed result: value and standard error arrays of the same shape, with named axes.

    axes: list of (name, unit, coords, origin); origin says what the coordinate is measured from.
    samples, n_effective: what index.json's "about" → "conventions" says they mean; n_effective is None where
    it has no meaning. units: the program's spelling (load_dataset gives CF units: UNITS).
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


# Attributes that count something (index.json writes every number as a double): read as Python ints when their
# value is a whole number.
INTEGER_ATTRS = frozenset({
    "hosts", "intruders", "slices", "bin", "drive", "x_averaged", "reference_x_averaged",
    "bootstrap_draws", "smoothing_binomial_rows", "force_pixel_values_per_bin", "clipped_pixels",
})


def _attr(key, v):
    if v is None:
        return np.nan
    if key in INTEGER_ATTRS and isinstance(v, float) and v.is_integer():
        return int(v)
    return v


def load_run(folder):
    """Loads every field of a run folder (or of an NPY export folder) with its error, axes and attributes.

    A run folder's fields must be the analysis its summary.json names (index.json "about" → "fields_hash"
    against summary.json "stats" → "fields_hash"): a pair that disagrees, left by a writer stopped between the
    two, raises InconsistentRun (a ValueError) naming the repair, `vibrobed analyze DIR`.

    Values, errors, units and axes are exactly index.json's and the NPY files'; counting attributes
    (INTEGER_ATTRS: hosts, intruders, slices, …) are ints; n_effective is None where index.json has none or 0
    (fields whose error is not a block standard error of single samples)."""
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
        attrs = {k: _attr(k, v) for k, v in e.get("attrs", {}).items()}
        n_eff = e.get("n_effective")
        fields[e["name"]] = Field(e["name"], e.get("label", e["name"]), e.get("units", ""), value, error, axes,
                                  e.get("samples", 0.0), n_eff if n_eff else None, attrs)
    return Run(folder, fields, about)


# The Dataset's units: one CF/UDUNITS spelling per unit (space-separated factors, signed integer exponents:
# "m-2", "J m-2"), which udunits2, cf_units and pint (through cf-xarray's registry) parse. The program's unit
# strings (index.json "units" and axis "unit") map here, with the factor the Dataset multiplies the values
# and errors by: per-pixel quantities become densities per m² (÷ pixel_m², the field's attribute), µJ become
# J. A string not in the table is kept as it is (factor 1). The program's spelling stays in the attribute
# vibrobed_units, the factor in vibrobed_scale.
#   program string        CF units   factor
UNITS = {
    "": ("1", "1"),
    "m": ("m", "1"),
    "s": ("s", "1"),
    "N/m": ("N m-1", "1"),                        # EOS pressure of the 2-D bed: force per length
    "hosts per pixel": ("m-2", "1/pixel2"),        # host centres per m²
    "µJ per pixel": ("J m-2", "1e-6/pixel2"),      # kinetic energy per m²
    "µJ per pixel per m": ("J m-3", "1e-6/pixel2"),  # its height derivative
    "intruder weights": ("1", "1"),               # a force over the intruder's weight (attribute intruder_weight_N)
    "hosts per sample": ("1", "1"),
}


def cf_units(program_units, pixel_m=None):
    """(CF units, factor) for one of the program's unit strings: Dataset values = factor × index.json values.
    Per-pixel units need pixel_m (without it they are kept as they are)."""
    if program_units not in UNITS:
        return program_units, 1.0
    units, factor = UNITS[program_units]
    if factor == "1":
        return units, 1.0
    if not pixel_m:
        return program_units, 1.0
    micro = 1e-6 if factor.startswith("1e-6") else 1.0
    return units, micro / (pixel_m * pixel_m)


def _dim_base(name, origin, coords):
    # Lab x (from the bed's left edge) and x from an intruder's centre are different axes: never one dim.
    if name == "x":
        relative = "intruder" in origin if origin else bool(len(coords) and coords.min() < 0)
        return "x_rel" if relative else "x"
    return name


def _axis_coords(dim, name, unit, c, origin, f, run):
    """The coordinate variables of one dim: the axis itself and, for phase slices and separation bins, their
    physical coordinates beside the index."""
    integer = name in ("slice", "bin") and np.all(c == np.round(c))
    main = c.astype(np.int64) if integer else c
    cu, _ = cf_units(unit)
    out = {dim: ((dim,), main, {"units": cu, "long_name": origin or name, "origin": origin})}
    pre = "" if dim == name else dim + "_"
    if name == "slice":
        slices = f.attrs.get("slices") or run.conventions.get("slices_per_cycle") or len(c)
        out[pre + "phase"] = ((dim,), c / float(slices),
                              {"units": "1", "long_name": "drive phase ωt/2π of the slice, from the drive's start "
                                                          "(floor at z = −A cos ωt: 0 at its lowest)"})
    elif name == "bin":
        width = f.attrs.get("bin_width_m", f.attrs.get("intruder_diameter_m"))
        d = f.attrs.get("intruder_diameter_m")
        if width:
            lo, hi = c * width, (c + 1) * width
            sep = "horizontal distance between the intruders' centres"
            out[dim + "_lo_m"] = ((dim,), lo, {"units": "m", "long_name": f"lower edge of the bin: {sep}"})
            out[dim + "_hi_m"] = ((dim,), hi, {"units": "m", "long_name": f"upper edge of the bin: {sep}"})
            out[pre + "sep_m"] = ((dim,), 0.5 * (lo + hi), {"units": "m", "long_name": f"bin centre: {sep}"})
            if d:
                out[pre + "sep_D"] = ((dim,), 0.5 * (lo + hi) / d,
                                      {"units": "1", "long_name": f"bin centre in intruder diameters D = {d} m"})
    return out


def load_dataset(folder, names=None):
    """The fields of a run as an xarray.Dataset that computes correctly: each field a variable NAME with
    NAME_error beside it (linked by the CF attribute ancillary_variables), in CF units (UNITS; values scaled
    accordingly), on dims shared by every field with the same axis: lab `x` and intruder-relative `x_rel`
    never alias, `z`, `slice` (with coord `phase` = ωt/2π), `bin` (with `bin_lo_m`, `bin_hi_m`, `sep_m`,
    `sep_D`), `separation`, `size`, `time`. Where two different axes of one name remain (bins of two
    lengths), the one most fields use keeps the name, the others are NAME_LENGTH. Labels, samples,
    n_effective (absent where it has no meaning) and attributes are attrs; what produced the run is in the
    Dataset's attrs."""
    try:
        import xarray as xr
    except ImportError as e:
        raise ImportError("load_dataset needs xarray (Debian: apt-get install python3-xarray); "
                          "load_run gives the same fields as numpy arrays") from e
    run = load_run(folder)
    chosen = [run[n] for n in names] if names else list(run)
    # One dim per distinct axis (name, unit, coordinates, origin).
    uses = {}
    for f in chosen:
        for name, unit, c, origin in f.axes:
            key = (name, unit, c.tobytes(), origin)
            uses.setdefault(key, [0, f, _dim_base(name, origin, c), len(c)])[0] += 1
    dim_of, taken = {}, set()
    for key, (n, _f, base, length) in sorted(uses.items(), key=lambda kv: -kv[1][0]):
        dim = base if base not in taken else f"{base}_{length}"
        i = 2
        while dim in taken:
            dim, i = f"{base}_{length}_{i}", i + 1
        taken.add(dim)
        dim_of[key] = dim
    coords = {}
    for key, (_n, f, _base, _len) in uses.items():
        name, unit, c, origin = next(a for a in f.axes if (a[0], a[1], a[2].tobytes(), a[3]) == key)
        coords.update(_axis_coords(dim_of[key], name, unit, c, origin, f, run))
    error_meaning = run.conventions.get("error", "one-sigma standard error")
    variables = {}
    for f in chosen:
        dims = [dim_of[(a[0], a[1], a[2].tobytes(), a[3])] for a in f.axes]
        units, factor = cf_units(f.units, f.attrs.get("pixel_m") or run.conventions.get("pixel_m"))
        attrs = {"long_name": f.label, "label": f.label, "units": units, "vibrobed_units": f.units,
                 "vibrobed_scale": factor, "samples": f.samples}
        if f.n_effective:
            attrs["n_effective"] = f.n_effective
        if f.error is not None:
            attrs["ancillary_variables"] = f.name + "_error"
        attrs.update(f.attrs)
        variables[f.name] = (dims, f.value * factor if factor != 1.0 else f.value, attrs)
        if f.error is not None:
            variables[f.name + "_error"] = (dims, f.error * factor if factor != 1.0 else f.error, {
                "long_name": f"standard error of {f.label}", "units": units, "vibrobed_units": f.units,
                "vibrobed_scale": factor, "standard_error_of": f.name, "meaning": error_meaning})
    ds_attrs = {"folder": folder}
    for k, v in run.producer.items():
        if v is not None:
            ds_attrs[f"producer_{k}"] = v
    for k in ("block_cycles", "block_seconds", "error", "samples", "n_effective"):
        if k in run.conventions:
            ds_attrs[f"conventions_{k}"] = run.conventions[k]
    return xr.Dataset(variables, coords=coords, attrs=ds_attrs)
