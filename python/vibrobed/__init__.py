"""Read vibrobed's outputs in Python.

    import vibrobed
    run = vibrobed.load_run("out/fig3")          # fields with errors, axes, attributes
    dn = run["dn2_b3"]                           # a Field: .value, .error, .axes, .attrs, .units, .jack
    run.scalars["halo_depth"]                    # summary.json's numbers: .value, .error, .jack
    ds = vibrobed.load_dataset("out/fig3")       # an xarray.Dataset (needs xarray): shared dims (x lab,
                                                 # x_rel from the intruder), phase and bin coords, CF units
    res = vibrobed.jackknife(lambda r: r["force_md_mean"].value[2:5].mean(), run)  # a derived number's
                                                 # error from the blocks: res.value, res.error, res.dof
    snaps = vibrobed.read_pvd("out/demo/export/vtk/particles.pvd")   # VTK snapshots
    frames = vibrobed.read_lammps_dump("out/demo/export/lammps/dump.lammpstrj")

A run folder's fields are read only when they are the analysis its summary.json names: a pair a stopped writer
left (fields of one length, summary of another) raises vibrobed.InconsistentRun, naming the repair
(`vibrobed analyze DIR`).

numpy is required; xarray only for load_dataset (netCDF: ds.to_netcdf with python3-netcdf4).
Install: pip install --no-build-isolation ./python (offline; setuptools from Debian).
"""

from .fields import INTEGER_ATTRS, UNITS, Field, InconsistentRun, Run, Scalar, cf_units, load_run, load_dataset
from .jackknife import Jackknife, JackknifeNaNWarning, jackknife
from .snapshots import Snapshot, read_vtp, read_pvd, read_lammps_dump

__all__ = ["INTEGER_ATTRS", "UNITS", "Field", "InconsistentRun", "Run", "Scalar", "cf_units", "load_run",
           "load_dataset", "Jackknife", "JackknifeNaNWarning", "jackknife", "Snapshot", "read_vtp", "read_pvd",
           "read_lammps_dump"]
