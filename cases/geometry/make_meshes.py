"""Write the meshes of cases/cad_tank_3d.toml (plain Python, no dependencies):

- water.stl  (ASCII STL): the still water, a 1.0 x 0.5 x 0.3 m block (a fill);
- pier.stl   (binary STL, as CAD tools export): an octagonal column, circumradius 0.06 m,
  0.45 m tall, standing on the floor at (0.7, 0.25) (a wall);
- buoy.obj   (Wavefront OBJ): a unit cube centred on the origin, made 0.12 m and turned 45 degrees
  about z by the scene's mesh keys (a floating body).

Run from anywhere: python3 cases/geometry/make_meshes.py
"""

import math
import struct
from pathlib import Path

HERE = Path(__file__).resolve().parent


def box(lo, hi):
    p = lambda i: (hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2])
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return [t for q in quads for t in ((p(q[0]), p(q[1]), p(q[2])), (p(q[0]), p(q[2]), p(q[3])))]


def prism(cx, cy, r, n, z0, z1):
    ring = [(cx + r * math.cos(2 * math.pi * (k + 0.5) / n), cy + r * math.sin(2 * math.pi * (k + 0.5) / n)) for k in range(n)]
    tris = []
    for k in range(n):
        (ax, ay), (bx, by) = ring[k], ring[(k + 1) % n]
        tris += [((ax, ay, z0), (bx, by, z0), (bx, by, z1)), ((ax, ay, z0), (bx, by, z1), (ax, ay, z1))]
        tris += [((cx, cy, z1), (ax, ay, z1), (bx, by, z1)), ((cx, cy, z0), (bx, by, z0), (ax, ay, z0))]
    return tris


def normal(t):
    (a, b, c) = t
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    l = math.sqrt(sum(x * x for x in n)) or 1.0
    return [x / l for x in n]


def ascii_stl(path, name, tris):
    lines = [f"solid {name}"]
    for t in tris:
        lines.append("  facet normal {:.6e} {:.6e} {:.6e}".format(*normal(t)))
        lines.append("    outer loop")
        lines += ["      vertex {:.9e} {:.9e} {:.9e}".format(*v) for v in t]
        lines += ["    endloop", "  endfacet"]
    lines.append(f"endsolid {name}")
    path.write_text("\n".join(lines) + "\n")


def binary_stl(path, tris):
    out = bytearray(b"binary STL written by make_meshes.py".ljust(80, b" "))
    out += struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<12fH", *normal(t), *[c for v in t for c in v], 0)
    path.write_bytes(bytes(out))


def obj(path, tris):
    verts, faces, index = [], [], {}
    for t in tris:
        f = []
        for v in t:
            if v not in index:
                index[v] = len(verts) + 1
                verts.append(v)
            f.append(index[v])
        faces.append(f)
    text = ["# unit cube centred on the origin"] + ["v {} {} {}".format(*v) for v in verts] + ["f {} {} {}".format(*f) for f in faces]
    path.write_text("\n".join(text) + "\n")


if __name__ == "__main__":
    ascii_stl(HERE / "water.stl", "water", box((0.0, 0.0, 0.0), (1.0, 0.5, 0.3)))
    binary_stl(HERE / "pier.stl", prism(0.7, 0.25, 0.06, 8, 0.0, 0.45))
    obj(HERE / "buoy.obj", box((-0.5, -0.5, -0.5), (0.5, 0.5, 0.5)))
