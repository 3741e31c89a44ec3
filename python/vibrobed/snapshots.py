"""Particle snapshots as `vibrobed run` exports them ([[export]] format = "vtk" or "lammps", src/io/snapshots.cpp):
VTK PolyData (.vtp: raw appended binary data arrays by default, ASCII with export.encoding = "ascii") listed in a
.pvd collection, and LAMMPS text dumps. The bed is 2D: x is horizontal (periodic), the height is the VTK/LAMMPS
y coordinate, the third coordinate is 0. Both formats count time from the drive's start (TIME, s) and steps as
drive steps (TIMESTEP)."""

import os
import xml.etree.ElementTree as ET

import numpy as np


class Snapshot:
    """One instant: arrays of length n (particles). x, z: positions (m); vx, vz: velocities (m/s); radius (m);
    species: 0 host, 1 intruder; id: 1-based particle ids where the file has them; time (s) and step where known;
    box: ((x_lo, x_hi), (z_lo, z_hi)) where the file gives it (LAMMPS); floor_z (m), the floor's height, and
    floor_vz (m/s), its velocity, at that instant where the file gives them (VTK: both, field data; LAMMPS:
    floor_z, the box's y lower bound), else None. omega (rad/s, counter-clockwise in the bed's x–z plane: LAMMPS's
    omegaz) and theta (rad, the angle each disk turned since the start) where the disks rotate (contact.friction
    > 0), else None."""

    def __init__(self, x, z, vx, vz, radius, species, ids=None, time=None, step=None, box=None):
        self.x, self.z, self.vx, self.vz = x, z, vx, vz
        self.radius = radius
        self.species = species
        self.ids = ids
        self.time = time
        self.step = step
        self.box = box
        self.floor_z = self.floor_vz = None
        self.omega = self.theta = None

    def __len__(self):
        return len(self.x)

    def __repr__(self):
        return f"Snapshot({len(self)} particles, time={self.time}, step={self.step})"


_VTK_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4", "UInt64": "<u8", "UInt32": "<u4",
              "UInt8": "u1", "Int8": "i1"}


def _array(node, components, blob=b"", header="UInt32"):
    fmt = node.get("format", "ascii")
    if fmt == "ascii":
        values = np.array(node.text.split(), dtype=float)
    elif fmt == "appended":
        # Raw appended data: at `offset` past the "_", a byte count (header_type), then the values.
        head = np.dtype(_VTK_TYPES[header])
        offset = int(node.get("offset"))
        count = int(np.frombuffer(blob, head, 1, offset)[0])
        kind = np.dtype(_VTK_TYPES[node.get("type")])
        values = np.frombuffer(blob, kind, count // kind.itemsize, offset + head.itemsize).astype(float)
    else:
        raise ValueError(f"DataArray {node.get('Name')!r} is {fmt!r}; this reader reads ascii and raw appended arrays")
    return values.reshape(-1, components) if components > 1 else values


def read_vtp(path, time=None):
    """One .vtp file: points, velocity, radius, species and ids; omega and theta where the disks rotate; its step,
    the floor's height and velocity (field data) where it has them."""
    with open(path, "rb") as f:
        raw = f.read()
    blob = b""
    marker = b'<AppendedData encoding="raw">'
    at = raw.find(marker)
    if at >= 0:
        blob = raw[raw.index(b"_", at + len(marker)) + 1:]
        raw = raw[:at] + b"</VTKFile>"
    root = ET.fromstring(raw)
    header = root.get("header_type", "UInt32")
    piece = root.find("./PolyData/Piece")
    if piece is None:
        raise ValueError(f"{path} is not VTK PolyData")
    n = int(piece.get("NumberOfPoints"))
    points = _array(piece.find("./Points/DataArray"), 3, blob, header)
    data = {a.get("Name"): a for a in piece.findall("./PointData/DataArray")}
    velocity = _array(data["velocity"], 3, blob, header)
    radius = _array(data["radius"], 1, blob, header)
    species = _array(data["species"], 1, blob, header).astype(int)
    ids = _array(data["id"], 1, blob, header).astype(int) if "id" in data else None
    field = {a.get("Name"): float(a.text) for a in root.findall("./PolyData/FieldData/DataArray")}
    if time is None and "TIME" in field:
        time = field["TIME"]
    if not (len(points) == len(velocity) == len(radius) == len(species) == n):
        raise ValueError(f"{path}: arrays of different lengths (NumberOfPoints = {n})")
    step = int(field["step"]) if "step" in field else None
    snap = Snapshot(points[:, 0], points[:, 1], velocity[:, 0], velocity[:, 1], radius, species, ids, time, step)
    snap.floor_z = field.get("floor_z")
    snap.floor_vz = field.get("floor_vz")
    if "omega" in data:
        snap.omega = _array(data["omega"], 1, blob, header)
        snap.theta = _array(data["theta"], 1, blob, header) if "theta" in data else None
    return snap


def read_pvd(path):
    """Every snapshot of a .pvd collection, in order, with its time (s) from the collection."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    out = []
    for ds in root.findall("./Collection/DataSet"):
        out.append(read_vtp(os.path.join(base, ds.get("file")), float(ds.get("timestep"))))
    return out


def read_lammps_dump(path):
    """Every frame of a LAMMPS text dump ("ITEM: ATOMS id type x y z vx vy vz fx fy fz radius"): type 1 is a host,
    2 an intruder (species = type − 1); y is the height. fx, fz: the force each particle felt at that step (N;
    the dump's fx and fy, None in older dumps); floor_z: the floor's height, the box's y lower bound (m); units:
    the ITEM: UNITS value ("si"), None without it; omega, theta: the columns omegaz and theta of a dump of
    rotating disks, None without them."""
    frames = []
    with open(path, encoding="ascii") as f:
        lines = iter(f.read().splitlines())
    item = None
    step = time = units = None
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
                frames[-1].fx, frames[-1].fz = c.get("fx"), c.get("fy")
                frames[-1].omega, frames[-1].theta = c.get("omegaz"), c.get("theta")
                frames[-1].floor_z = box[1][0] if len(box) >= 2 else None
                frames[-1].units = units
                step = time = units = None
                box = []
            continue
        if item == "TIMESTEP":
            step = int(line)
        elif item == "TIME":
            time = float(line)
        elif item == "UNITS":
            units = line.strip()
        elif item == "NUMBER OF ATOMS":
            n = int(line)
        elif item is not None and item.startswith("BOX BOUNDS"):
            box.append(tuple(float(v) for v in line.split()[:2]))
    return frames
