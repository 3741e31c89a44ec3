"""A run folder's analysed fields: DIR/fields/index.json and the NPY arrays it names (src/io/npy.cpp)."""

import json
import os

import numpy as np


class Field:
    """One analysed result: value and standard error arrays of the same shape, with named axes.

    axes: list of (name, unit, coords, origin); origin says what the coordinate is measured from.
    samples, n_effective: what index.json's "about" → "conventions" says they mean; n_effective is None where
    it has no meaning. units: the program's spelling (load_dataset gives CF units: UNITS).
    jack: the jackknife replicas, [J, *shape] (replica j: the field computed with one block of one independent
    run left out; NaN where an entry cannot be formed without that block), or None where the analysis kept
    none (the large maps); jack_groups: the replicas of each independent run, in order (the run's blocks, then
    its reference's), summing to J. vibrobed.jackknife turns them into the error of any derived quantity.
    """

    def __init__(self, name, label, units, value, error, axes, samples, n_effective, attrs, jack=None,
                 jack_groups=()):
        self.name = name
        self.label = label
        self.units = units
        self.value = value
        self.error = error
        self.axes = axes
        self.samples = samples
        self.n_effective = n_effective
        self.attrs = attrs
        self.jack = jack
        self.jack_groups = tuple(jack_groups)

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


class Scalar:
    """One number of summary.json's stats.scalars: value, error, unit, samples, n_effective (None where it has
    no meaning), and its jackknife replicas as Field's (jack: [J] or None, jack_groups)."""

    def __init__(self, name, unit, value, error, samples, n_effective, jack=None, jack_groups=()):
        self.name = name
        self.unit = unit
        self.value = value
        self.error = error
        self.samples = samples
        self.n_effective = n_effective
        self.jack = jack
        self.jack_groups = tuple(jack_groups)

    def __repr__(self):
        return f"Scalar({self.name!r}, {self.value} ± {self.error} [{self.unit}])"


class Named(dict):
    """A dict whose missing key names what there is."""

    def __init__(self, items, what):
        super().__init__(items)
        self.what = what

    def __missing__(self, name):
        raise KeyError(f"{self.what} has no {name!r}; it has: {', '.join(sorted(self)) or 'none'}")


class Run:
    """The fields of one run folder, by name, with what produced them (`producer`) and what their errors,
    samples and axes mean (`conventions`), as index.json records them; `scalars` (name → Scalar) are
    summary.json's stats.scalars (empty for an export folder, which has no summary)."""

    def __init__(self, folder, fields, about, scalars=None):
        self.folder = folder
        self.fields = fields
        self.about = about
        self.producer = about.get("producer", {})
        self.conventions = about.get("conventions", {})
        self.scalars = Named(scalars or {}, f"{folder}/summary.json's stats.scalars")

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
    """summary.json beside a run's fields, as a dict (None where there is none to read and the fields were
    written before the pair was recorded)."""
    # index.json's "about" names the analysis that wrote the fields ("fields_hash", "cycles"); summary.json's
    # "stats" names the same one (src/io/npy.cpp, check_fields_match_summary).
    path = os.path.join(folder, "summary.json")
    if "fields_hash" not in about:
        # Fields written before the pair was recorded, or not by a run's analysis: a summary is read if it can be.
        try:
            with open(path, encoding="utf-8") as f:
                summary = json.load(f)
        except (OSError, ValueError):
            return None
        return summary if isinstance(summary, dict) else None
    ident, cycles = about["fields_hash"], about.get("cycles")
    repair = (f"; nothing was read: `vibrobed run --resume --out {folder}` finishes a run that was stopped, "
              f"`vibrobed analyze {folder}` rewrites both from its saved statistics")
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
    return summary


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


def _jack_groups(groups, where, repair):
    # The replicas of each independent run: whole numbers (index.json writes numbers as doubles), at least two
    # (a run of one block has no spread: its variance would silently be left out), as io::read_fields asks.
    if (not isinstance(groups, list) or not groups
            or not all(isinstance(g, (int, float)) and g >= 2 and float(g).is_integer() for g in groups)):
        raise ValueError(f"{where}: jackknife groups {groups!r} are not a list of whole numbers of at least 2 (the "
                         f"replicas of each independent run, one per block); {repair}")
    return tuple(int(g) for g in groups)


def _read_jack(fdir, e, shape, repair):
    """A field's jackknife replicas [J, *shape] and groups from its index.json entry, or (None, ())."""
    jk = e.get("jackknife")
    if jk is None:
        return None, ()
    where = f"{os.path.join(fdir, 'index.json')}, field {e['name']}"
    if not isinstance(jk, dict) or "file" not in jk or "groups" not in jk:
        raise ValueError(f"{where}: \"jackknife\" is {jk!r}, not {{\"file\": NAME.jack.npy, \"groups\": [B_1, "
                         f"...]}}; {repair}")
    groups = _jack_groups(jk["groups"], where, repair)
    path = os.path.join(fdir, jk["file"])
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: the jackknife replicas of {e['name']} that index.json names are missing "
                                f"(a partial copy?); {repair}")
    jack = np.load(path)
    want = (sum(groups),) + shape
    if jack.shape != want:
        raise ValueError(f"{jk['file']}: shape {jack.shape} is not index.json's [J, *shape] = {want} for field "
                         f"{e['name']} (J = {sum(groups)}, the sum of groups {list(groups)}): the file and index.json "
                         f"are not of one analysis; {repair}")
    return jack, groups


def _number(v):
    return np.nan if v is None else v  # JSON has no NaN: the program writes null


def _read_scalars(summary, path, repair):
    """summary.json's stats.scalars as name → Scalar, with their jackknife replicas where it has them."""
    stats = summary.get("stats") if isinstance(summary, dict) else None
    raw = stats.get("scalars", {}) if isinstance(stats, dict) else {}
    out = {}
    for name, s in raw.items():
        if not isinstance(s, dict):
            continue
        jack, groups = None, ()
        if "jackknife" in s or "jackknife_groups" in s:
            where = f"{path}, stats.scalars.{name}"
            groups = _jack_groups(s.get("jackknife_groups"), where, repair)
            values = s.get("jackknife")
            if not isinstance(values, list) or len(values) != sum(groups):
                n = len(values) if isinstance(values, list) else values
                raise ValueError(f"{where}: jackknife has {n} values, not J = {sum(groups)} (the sum of "
                                 f"jackknife_groups {list(groups)}); {repair}")
            jack = np.array([_number(v) for v in values], dtype=float)
        n_eff = s.get("n_effective")
        out[name] = Scalar(name, s.get("unit", ""), _number(s.get("value")), _number(s.get("error")),
                           s.get("samples", 0.0), n_eff if n_eff else None, jack, groups)
    return out


def load_run(folder):
    """Loads every field of a run folder (or of an NPY export folder) with its error, axes and attributes, and
    a run folder's summary.json scalars (Run.scalars).

    A run folder's fields must be the analysis its summary.json names (index.json "about" → "fields_hash"
    against summary.json "stats" → "fields_hash"): a pair that disagrees, left by a writer stopped between the
    two, raises InconsistentRun (a ValueError) naming the repair, `vibrobed analyze DIR`.

    Values, errors, units and axes are exactly index.json's and the NPY files'; counting attributes
    (INTEGER_ATTRS: hosts, intruders, slices, …) are ints; n_effective is None where index.json has none or 0
    (fields whose error is not a block standard error of single samples). Jackknife replicas (Field.jack,
    Scalar.jack) whose shape or count disagrees with index.json's groups raise ValueError naming the file."""
    fdir = _fields_dir(folder)
    with open(os.path.join(fdir, "index.json"), encoding="utf-8") as f:
        doc = json.load(f)
    summary = None
    if fdir != folder:
        summary = _check_summary(folder, doc.get("about", {}) if isinstance(doc, dict) else {})
    # Version 1 was the bare list of fields; version 2 is {"about": ..., "fields": [...]}.
    entries, about = (doc, {}) if isinstance(doc, list) else (doc["fields"], doc.get("about", {}))
    repair = (f"`vibrobed analyze {folder}` rewrites the fields and summary.json" if fdir != folder else
              "export them again from the run (after `vibrobed analyze RUN` if its own fields are refused too)")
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
        jack, groups = _read_jack(fdir, e, shape, repair)
        axes = [(a["name"], a.get("unit", ""), np.asarray(a["coords"], dtype=float), a.get("origin", ""))
                for a in e["axes"]]
        attrs = {k: _attr(k, v) for k, v in e.get("attrs", {}).items()}
        n_eff = e.get("n_effective")
        fields[e["name"]] = Field(e["name"], e.get("label", e["name"]), e.get("units", ""), value, error, axes,
                                  e.get("samples", 0.0), n_eff if n_eff else None, attrs, jack, groups)
    scalars = _read_scalars(summary, os.path.join(folder, "summary.json"), repair) if summary else {}
    return Run(folder, fields, about, scalars)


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
    "m²": ("m2", "1"),
    "m²/s": ("m2 s-1", "1"),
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


# What a replica is, for the Dataset's NAME_jack variables.
JACK_MEANING = (
    "replica j: the field computed again with one block of one independent run left out; jackknife_groups counts "
    "the replicas of each independent run, in order (the run's blocks, then its reference run's). The standard "
    "error of any quantity q derived from the fields is sigma^2 = sum_g (B_g - 1)/B_g sum_(j in g) (q_j - "
    "mean_g q)^2, which carries every covariance between entries (vibrobed.jackknife); NaN where the entry "
    "cannot be formed without that block")


def _block_dims(fields, taken):
    """groups → the dim of the replicas with those groups: `block` for the groups most fields have (one
    analysis gives every field the same), `block_J` for any other."""
    count = {}
    for f in fields:
        if f.jack is not None:
            count[f.jack_groups] = count.get(f.jack_groups, 0) + 1
    out = {}
    for groups, _n in sorted(count.items(), key=lambda kv: -kv[1]):
        dim, i = ("block" if "block" not in taken else f"block_{sum(groups)}"), 2
        while dim in taken:
            dim, i = f"block_{sum(groups)}_{i}", i + 1
        taken.add(dim)
        out[groups] = dim
    return out


def _block_coords(dim, groups):
    # The replica index, the independent run each replica leaves a block of (0: the run, 1: its reference),
    # and the replica's place within that run's replicas.
    group = np.concatenate([np.full(b, g, dtype=np.int64) for g, b in enumerate(groups)])
    within = np.concatenate([np.arange(b, dtype=np.int64) for b in groups])
    return {
        dim: ((dim,), np.arange(sum(groups), dtype=np.int64),
              {"units": "1", "long_name": "jackknife replica: the analysis with one block of one independent run "
                                          "left out", "jackknife_groups": " ".join(str(g) for g in groups)}),
        dim + "_group": ((dim,), group, {"units": "1", "long_name": "the independent run whose block the replica "
                                                                   "leaves out (0: the run, 1: its reference run)"}),
        dim + "_within": ((dim,), within, {"units": "1", "long_name": "the replica's place among its run's "
                                                                     "replicas (one per block)"}),
    }


def load_dataset(folder, names=None):
    """The fields of a run as an xarray.Dataset that computes correctly: each field a variable NAME with
    NAME_error beside it (linked by the CF attribute ancillary_variables), in CF units (UNITS; values scaled
    accordingly), on dims shared by every field with the same axis: lab `x` and intruder-relative `x_rel`
    never alias, `z`, `slice` (with coord `phase` = ωt/2π), `bin` (with `bin_lo_m`, `bin_hi_m`, `sep_m`,
    `sep_D`), `separation`, `size`, `time`. Where two different axes of one name remain (bins of two
    lengths), the one most fields use keeps the name, the others are NAME_LENGTH. Labels, samples,
    n_effective (absent where it has no meaning) and attributes are attrs; what produced the run is in the
    Dataset's attrs. A field with jackknife replicas has NAME_jack beside it over ("block", *dims) (attrs: what
    a replica is, jackknife_groups; coords block_group, block_within), also named in ancillary_variables;
    vibrobed.jackknife(fn, ds) gives the error of what fn derives."""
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
    block_of = _block_dims(chosen, taken)
    for groups, dim in block_of.items():
        coords.update(_block_coords(dim, groups))
    error_meaning = run.conventions.get("error", "one-sigma standard error")
    variables = {}
    for f in chosen:
        dims = [dim_of[(a[0], a[1], a[2].tobytes(), a[3])] for a in f.axes]
        units, factor = cf_units(f.units, f.attrs.get("pixel_m") or run.conventions.get("pixel_m"))
        attrs = {"long_name": f.label, "label": f.label, "units": units, "vibrobed_units": f.units,
                 "vibrobed_scale": factor, "samples": f.samples}
        if f.n_effective:
            attrs["n_effective"] = f.n_effective
        linked = ([f.name + "_error"] if f.error is not None else []) + ([f.name + "_jack"] if f.jack is not None
                                                                          else [])
        if linked:
            attrs["ancillary_variables"] = " ".join(linked)  # CF: a blank-separated list
        attrs.update(f.attrs)
        variables[f.name] = (dims, f.value * factor if factor != 1.0 else f.value, attrs)
        if f.error is not None:
            variables[f.name + "_error"] = (dims, f.error * factor if factor != 1.0 else f.error, {
                "long_name": f"standard error of {f.label}", "units": units, "vibrobed_units": f.units,
                "vibrobed_scale": factor, "standard_error_of": f.name, "meaning": error_meaning})
        if f.jack is not None:
            variables[f.name + "_jack"] = ([block_of[f.jack_groups]] + dims, f.jack * factor if factor != 1.0
                                           else f.jack, {
                "long_name": f"jackknife replicas of {f.label}", "units": units, "vibrobed_units": f.units,
                "vibrobed_scale": factor, "jackknife_of": f.name,
                "jackknife_groups": " ".join(str(g) for g in f.jack_groups), "meaning": JACK_MEANING})
    ds_attrs = {"folder": folder}
    for k, v in run.producer.items():
        if v is not None:
            ds_attrs[f"producer_{k}"] = v
    for k in ("block_cycles", "block_seconds", "error", "samples", "n_effective"):
        if k in run.conventions:
            ds_attrs[f"conventions_{k}"] = run.conventions[k]
    return xr.Dataset(variables, coords=coords, attrs=ds_attrs)
