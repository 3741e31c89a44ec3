"""The snapshot readers' rotation (issue 25 §3) on hand-written files, no simulation: a LAMMPS dump with the
columns omegaz theta and a .vtp (ASCII and raw appended) with arrays omega, theta give Snapshot.omega and .theta
with their values and signs; the same files without them give None (a frictionless run's exports).

    /usr/bin/python3 tests/python/test_snapshots_rotation.py WORKDIR
"""

import os
import shutil
import struct
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
from vibrobed.snapshots import read_lammps_dump, read_vtp  # noqa: E402

WORK = sys.argv.pop(1) if len(sys.argv) > 1 else "/tmp/vb_snapshots_rotation"
OMEGA, THETA = [12.5, -3.25], [0.75, -40.0]  # rad/s, rad: one disk turning each way


def dump(rotates):
    cols = "id type x y z vx vy vz fx fy fz radius" + (" omegaz theta" if rotates else "")
    rows = [f"{i + 1} 1 0.01 0.002 0 0.1 0 0 0 0 0 0.001" + (f" {OMEGA[i]} {THETA[i]}" if rotates else "")
            for i in range(2)]
    return ("ITEM: UNITS\nsi\nITEM: TIME\n0.5\nITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\n"
            "ITEM: BOX BOUNDS pp ff pp\n0 0.03\n0 0.01\n-0.001 0.001\nITEM: ATOMS " + cols + "\n" + "\n".join(rows) + "\n")


def vtp(rotates, binary):
    """A two-point .vtp as src/io/snapshots.cpp writes it (UInt64 headers for appended arrays)."""
    arrays = [("Int64", "id", 1, [1, 2]), ("Float64", "radius", 1, [0.001, 0.001]),
              ("Float64", "velocity", 3, [0.1, 0, 0, 0.1, 0, 0]), ("UInt8", "species", 1, [0, 1])]
    if rotates:
        arrays += [("Float64", "omega", 1, OMEGA), ("Float64", "theta", 1, THETA)]
    blob, body = b"", ""
    for kind, name, comps, values in arrays + [("Float64", "", 3, [0.01, 0.002, 0, 0.02, 0.003, 0])]:
        head = f'<DataArray type="{kind}"' + (f' Name="{name}"' if name else "") + \
            (f' NumberOfComponents="{comps}"' if comps > 1 else "")
        if binary:
            fmt = {"Int64": "q", "Float64": "d", "UInt8": "B"}[kind]
            data = struct.pack(f"<{len(values)}{fmt}", *values)
            body += head + f' format="appended" offset="{len(blob)}"/>\n'
            blob += struct.pack("<Q", len(data)) + data
        else:
            body += head + ' format="ascii">' + " ".join(repr(v) for v in values) + "</DataArray>\n"
    points = body[body.rindex("<DataArray"):]
    body = body[:body.rindex("<DataArray")]
    text = ('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
            'header_type="UInt64">\n<PolyData>\n<Piece NumberOfPoints="2" NumberOfVerts="0">\n<PointData>\n' +
            body + "</PointData>\n<Points>\n" + points + "</Points>\n</Piece>\n</PolyData>\n")
    raw = text.encode()
    if binary:
        raw += b'<AppendedData encoding="raw">\n_' + blob + b"\n</AppendedData>\n"
    return raw + b"</VTKFile>\n"


class Rotation(unittest.TestCase):
    def setUp(self):
        shutil.rmtree(WORK, ignore_errors=True)
        os.makedirs(WORK)

    def write(self, name, content):
        path = os.path.join(WORK, name)
        with open(path, "wb") as f:
            f.write(content if isinstance(content, bytes) else content.encode())
        return path

    def test_lammps_omegaz_and_theta(self):
        s = read_lammps_dump(self.write("r.lammpstrj", dump(True)))[0]
        np.testing.assert_array_equal(s.omega, OMEGA)
        np.testing.assert_array_equal(s.theta, THETA)
        s = read_lammps_dump(self.write("p.lammpstrj", dump(False)))[0]
        self.assertIsNone(s.omega)
        self.assertIsNone(s.theta)

    def test_vtp_omega_and_theta_ascii_and_binary(self):
        for binary in (False, True):
            s = read_vtp(self.write(f"r{binary}.vtp", vtp(True, binary)))
            np.testing.assert_array_equal(s.omega, OMEGA)
            np.testing.assert_array_equal(s.theta, THETA)
            np.testing.assert_array_equal(s.species, [0, 1])
            s = read_vtp(self.write(f"p{binary}.vtp", vtp(False, binary)))
            self.assertIsNone(s.omega)
            self.assertIsNone(s.theta)


if __name__ == "__main__":
    unittest.main()
