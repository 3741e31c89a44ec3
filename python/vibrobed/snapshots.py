"""Particle snapshots as `vibrobed run` exports them ([[export]] format = "vtk" or "lammps", src/app/snapshots.cpp):
VTK PolyData (.vtp, ASCII data arrays) listed in a .pvd collection, and LAMMPS text dumps. The bed is 2D: x is
horizontal (periodic), the height is the VTK/LAMMPS y coordinate, the third coordinate is 0."""

import os
import xml.etree.ElementTree as ET

import numpy as np


class Snapshot:
    """One instant: arrays of length n (particles). x, z: positions (m); vx, vz: velocities (m/s); radius (m);
    species: 0 host, 1 intruder; id: 1-based particle ids where the file has them; time (s) and step where known;
    box: ((x_lo, x_hi), (z_lo, z_hi)) where the file gives it (LAMMPS)."""

    def __init__(self, x, z, vx, vz, radius, species, ids=None, time=None, step=None, box=None):
        self.x, self.z, self.vx, self.vz = x, z, vx, vz
        self.radius = radius
        self.species = species
        self.ids = ids
        self.time = time
        self.step = step
        self.box = box

    def __len__(self):
        return len(self.x)

    def __repr__(self):
        return f"Snapshot({len(self)} particles, time={self.time}, step={self.step})"


def _array(node, components):
    if node.get("format", "ascii") != "ascii":
        raise ValueError(f"DataArray {node.get('Name')!r} is {node.get('format')!r}; this reader reads ASCII arrays")
    values = np.array(node.text.split(), dtype=float)
    return values.reshape(-1, components) if components > 1 else values


def read_vtp(path, time=None):
    """One .vtp file: points, velocity, radius and species."""
    root = ET.parse(path).getroot()
    piece = root.find("./PolyData/Piece")
    if piece is None:
        raise ValueError(f"{path} is not VTK PolyData")
    n = int(piece.get("NumberOfPoints"))
    points = _array(piece.find("./Points/DataArray"), 3)
    data = {a.get("Name"): a for a in piece.findall("./PointData/DataArray")}
    velocity = _array(data["velocity"], 3)
    radius = _array(data["radius"], 1)
    species = _array(data["species"], 1).astype(int)
    ids = _array(data["id"], 1).astype(int) if "id" in data else None
    if not (len(points) == len(velocity) == len(radius) == len(species) == n):
        raise ValueError(f"{path}: arrays of different lengths (NumberOfPoints = {n})")
    return Snapshot(points[:, 0], points[:, 1], velocity[:, 0], velocity[:, 1], radius, species, ids, time)


def read_pvd(path):
    """Every snapshot of a .pvd collection, in order, with its time (s) from the collection."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    out = []
    for ds in root.findall("./Collection/DataSet"):
        out.append(read_vtp(os.path.join(base, ds.get("file")), float(ds.get("timestep"))))
    return out


def read_lammps_dump(path):
    """Every frame of a LAMMPS text dump ("ITEM: ATOMS id type x y z vx vy vz radius"): type 1 is a host, 2 an
    intruder (species = type − 1); y is the height."""
    frames = []
    with open(path, encoding="ascii") as f:
        lines = iter(f.read().splitlines())
    item = None
    step = time = None
    box = []
    n = 0
    for line in lines:
        if line.startswith("ITEM: "):
            item = line[6:]
            if item.startswith("ATOMS"):
                cols = item.split()[1:]
                rows = np.array([next(lines).split() for _ in range(n)], dtype=float).reshape(n, len(cols))
                c = {name: rows[:, i] for i, name in enumerate(cols)}
                frames.append(Snapshot(c["x"], c["y"], c.get("vx"), c.get("vy"), c.get("radius"),
                                       c["type"].astype(int) - 1, c["id"].astype(int) if "id" in c else None,
                                       time, step, (box[0], box[1]) if len(box) >= 2 else None))
                step = time = None
                box = []
            continue
        if item == "TIMESTEP":
            step = int(line)
        elif item == "TIME":
            time = float(line)
        elif item == "NUMBER OF ATOMS":
            n = int(line)
        elif item is not None and item.startswith("BOX BOUNDS"):
            box.append(tuple(float(v) for v in line.split()[:2]))
    return frames
