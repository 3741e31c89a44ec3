"""The error of a quantity a user derives from a run's fields: the jackknife over the analysis' blocks.

The analysis keeps, for every field but the large maps, J replicas: replica j is the field computed again with
one block of one independent run left out (index.json "jackknife"; Field.jack, Scalar.jack, the Dataset's
NAME_jack). A quantity q evaluated on the full values and on each replica has the standard error

    σ² = Σ_g v_g,   v_g = (B_g − 1)/B_g · Σ_{j∈g} (q_j − q̄_g)²,

g the independent runs (the run's blocks, then its reference's), B_g their replicas, q̄_g their mean: for a
mean over B blocks it is the batch-means error s/√B exactly, independent runs' variances add, and every
covariance between the entries q uses (pixels, slices, bins, n and K) is carried. Its degrees of freedom are
Welch–Satterthwaite's, ν = (Σ_g v_g)² / Σ_g v_g² / (B_g − 1): the Student t to test it with.
"""

import re
import warnings

import numpy as np

from .fields import Field, Named, Run, Scalar


class JackknifeNaNWarning(RuntimeWarning):
    """Some replicas of a derived quantity are NaN (an entry that cannot be formed without one block): their
    errors are NaN, not computed from the other replicas."""


class Jackknife:
    """What vibrobed.jackknife gives: value (fn on the full values), error (one sigma), dof (Welch–Satterthwaite
    ν; NaN where the error is 0 or NaN), groups (B_g), variances (v_g per group, summing to error²), replicas
    (q_j, [J, *shape]). Unpacks as value, error, dof; floats for a scalar q, arrays (DataArrays where fn gives
    one) of q's shape otherwise."""

    def __init__(self, value, error, dof, groups, variances, replicas):
        self.value = value
        self.error = error
        self.dof = dof
        self.groups = groups
        self.variances = variances
        self.replicas = replicas

    def __iter__(self):
        return iter((self.value, self.error, self.dof))

    def __repr__(self):
        return f"Jackknife({self.value} ± {self.error}, dof {self.dof}, groups {list(self.groups)})"


def jackknife(fn, data, dim="block"):
    """The value, error and degrees of freedom of fn(data), from data's jackknife replicas.

    data is a Run (load_run), a Field, or an xarray Dataset (load_dataset); fn receives an object of the same
    kind: first with the full values, then once per replica with every field's value (a Dataset's variable)
    replaced by that replica's. Errors stay the full analysis' (weights built from them are held fixed); fields
    without replicas (the large maps) and replicas of other groups are left out, and using one raises KeyError
    naming it. fn returns a number or an array (of one shape for every replica). Where a replica gives NaN and
    the full value does not, the error is NaN and a JackknifeNaNWarning says how many: never a silent drop.
    dim: a Dataset's replica dim (load_dataset's `block`; `block_J` where a field has an axis named block).

        res = vibrobed.jackknife(lambda r: r["dband1_rel"].value[:, far].mean(), run)
        res.value, res.error, res.dof
    """
    if isinstance(data, Field):
        full, replica, groups, missing = _field_views(data)
    elif isinstance(data, Run):
        full, replica, groups, missing = _run_views(data)
    elif hasattr(data, "data_vars") and hasattr(data, "drop_dims"):
        full, replica, groups, missing = _dataset_views(data, dim)
    else:
        raise TypeError(f"jackknife: data is a {type(data).__name__}; give a vibrobed Run (load_run), Field or an "
                        f"xarray Dataset (load_dataset)")
    q_full = _explained(fn, full, missing)
    value = np.asarray(q_full, dtype=float)
    reps = []
    for j in range(sum(groups)):
        q = np.asarray(_explained(fn, replica(j), missing), dtype=float)
        if q.shape != value.shape:
            raise ValueError(f"jackknife: fn gave shape {q.shape} for replica {j} but {value.shape} for the full "
                             f"values: it must derive one quantity of one shape")
        reps.append(q)
    return _combine(q_full, value, np.stack(reps), groups)


def _explained(fn, x, missing):
    # A Dataset's left-out variable raises xarray's KeyError or AttributeError, which only says it is absent.
    try:
        return fn(x)
    except (KeyError, AttributeError) as e:
        said = str(e)
        for name, why in missing.items():
            if re.search(r"(?<![\w])" + re.escape(name) + r"(?![\w])", said):
                raise KeyError(why) from e
        raise


def _combine(q_full, value, reps, groups):
    variances, lo = [], 0
    for b in groups:
        block = reps[lo:lo + b]
        variances.append((b - 1) / b * ((block - block.mean(axis=0)) ** 2).sum(axis=0))
        lo += b
    var = np.sum(variances, axis=0)
    error = np.sqrt(var)
    # Welch–Satterthwaite; a group of one replica carries no variance (its factor is 0) and no dof.
    den = np.sum([v * v / (b - 1) for v, b in zip(variances, groups) if b > 1], axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        dof = np.where(den > 0, var * var / np.where(den > 0, den, 1.0), np.nan)
    lost = np.isnan(reps).any(axis=0) & ~np.isnan(value)
    if np.any(lost):
        n_rep = int(np.isnan(reps).reshape(len(reps), -1)[:, np.ravel(lost)].any(axis=1).sum())
        warnings.warn(f"jackknife: {int(np.sum(lost))} of {value.size} entries of the quantity are NaN in {n_rep} of "
                      f"the {len(reps)} replicas (something it uses cannot be formed without one block, e.g. a bin "
                      f"seen only there): their error is NaN, not computed from the remaining replicas",
                      JackknifeNaNWarning, stacklevel=3)
    shaped = (lambda a: float(a)) if value.ndim == 0 else _like(q_full)
    value_out = q_full if value.ndim and hasattr(q_full, "dims") else shaped(value)
    return Jackknife(value_out, shaped(error), shaped(dof), tuple(groups), [shaped(v) for v in variances], reps)


def _like(q_full):
    # A DataArray keeps its dims and coords for the error and dof; anything else becomes an ndarray.
    if hasattr(q_full, "dims") and hasattr(q_full, "copy"):
        return lambda a: q_full.copy(data=np.asarray(a, dtype=float)).rename(None)
    return lambda a: np.asarray(a, dtype=float)


def _common_groups(items, what):
    """The groups most items with replicas have (one analysis gives all the same); ValueError without any."""
    count = {}
    for g in items:
        if g:
            count[g] = count.get(g, 0) + 1
    if not count:
        raise ValueError(f"jackknife: {what} has no jackknife replicas (analysed by a program that kept none, or "
                         f"only large maps): `vibrobed analyze DIR` writes them for every field of at most "
                         f"10 000 entries")
    return max(count, key=count.get)


def _replica_field(f, jack):
    return Field(f.name, f.label, f.units, jack, f.error, f.axes, f.samples, f.n_effective, f.attrs)


def _field_views(f):
    groups = _common_groups([f.jack_groups if f.jack is not None else ()], f"field {f.name}")
    return _replica_field(f, f.value), lambda j: _replica_field(f, f.jack[j]), groups, {}


class _ReplicaRun(Run):
    """A Run whose fields are one replica's: a field left out (no replicas, or of other groups) raises KeyError
    saying why."""

    def __init__(self, run, fields, scalars, missing):
        super().__init__(run.folder, fields, run.about, scalars)
        self.missing = missing
        self.scalars = _MissingNamed(scalars, f"{run.folder}/summary.json's stats.scalars", missing)

    def __getitem__(self, name):
        if name in self.missing and name not in self.fields:
            raise KeyError(self.missing[name])
        return super().__getitem__(name)


class _MissingNamed(Named):
    def __init__(self, items, what, missing):
        super().__init__(items, what)
        self.missing = missing

    def __missing__(self, name):
        if name in self.missing:
            raise KeyError(self.missing[name])
        return super().__missing__(name)


def _why_left_out(name, groups, common):
    if not groups:
        return (f"jackknife: {name} has no replicas (the analysis keeps none for fields of over 10 000 entries): "
                f"derive the quantity from fields that have them (Field.jack), e.g. the band or profile fields")
    return f"jackknife: {name}'s replicas have groups {list(groups)}, not the others' {list(common)}"


def _run_views(run):
    def groups_of(x):
        return x.jack_groups if x.jack is not None else ()
    common = _common_groups([groups_of(f) for f in run] + [groups_of(s) for s in run.scalars.values()],
                            f"run {run.folder}")
    fields = {n: f for n, f in run.fields.items() if groups_of(f) == common}
    scalars = {n: s for n, s in run.scalars.items() if groups_of(s) == common}
    missing = {n: _why_left_out(n, groups_of(f), common) for n, f in run.fields.items() if n not in fields}
    missing.update({n: _why_left_out(f"scalar {n}", groups_of(s), common) for n, s in run.scalars.items()
                    if n not in scalars})

    def view(j):
        fs = {n: _replica_field(f, f.value if j is None else f.jack[j]) for n, f in fields.items()}
        ss = {n: _replica_scalar(s, j) for n, s in scalars.items()}
        return _ReplicaRun(run, fs, ss, missing)
    return view(None), view, common, {}


def _replica_scalar(s, j):
    return Scalar(s.name, s.unit, s.value if j is None else float(s.jack[j]), s.error, s.samples, s.n_effective)


def _dataset_views(ds, dim):
    # A replica dim is one load_dataset made: it has its coordinate DIM_group (an axis of a field never does).
    if dim not in ds.dims or dim + "_group" not in ds.coords:
        raise ValueError(f"jackknife: the Dataset has no replica dim {dim!r} (with coordinate {dim}_group), so no "
                         f"jackknife replicas (NAME_jack): load it with vibrobed.load_dataset from an analysis that "
                         f"keeps them (`vibrobed analyze DIR`)")
    group = ds[dim + "_group"].values
    groups = tuple(int(np.sum(group == g)) for g in np.unique(group))
    if np.any(np.diff(group) < 0):
        raise ValueError(f"jackknife: the Dataset's {dim}_group is not in run order: {group}")
    base = ds.drop_dims([d for d in ds.dims if d + "_group" in ds.coords])
    kept = [v for v in base.data_vars if v + "_jack" in ds and ds[v + "_jack"].dims[0] == dim]
    errors = [v + "_error" for v in kept if v + "_error" in base]
    missing = {v: (f"jackknife: {v}'s replicas are over {ds[v + '_jack'].dims[0]}, not {dim}" if v + "_jack" in ds
                   else _why_left_out(v, (), groups)) for v in base.data_vars if v not in kept and v not in errors}
    base = base.drop_vars(list(missing))

    def view(j):
        if j is None:
            return base
        out = base.copy()
        for v in kept:
            out[v] = out[v].copy(data=ds[v + "_jack"].isel({dim: j}).values)
        return out
    return base, view, groups, missing
