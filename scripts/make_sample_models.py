#!/usr/bin/env python3
"""Writes the demo meshes under samples/models/ (run once; the outputs are committed).

torus.ply  binary PLY with vertex colours   (obj_id 1)
box.obj    OBJ + MTL + PNG texture          (obj_id 2)
sphere.ply binary PLY with vertex colours   (obj_id 3)
cone.ply   binary PLY, no colours           (distractor)
All in metres, Z up. Standard library only.
"""
import math
import os
import struct
import zlib

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "samples", "models")


def write_ply(path, verts, faces, colors=None):
    header = ["ply", "format binary_little_endian 1.0", "comment gtforge demo model (metres)",
              f"element vertex {len(verts)}", "property float x", "property float y", "property float z"]
    if colors:
        header += ["property uchar red", "property uchar green", "property uchar blue"]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices", "end_header"]
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode())
        for i, v in enumerate(verts):
            f.write(struct.pack("<3f", *v))
            if colors:
                f.write(struct.pack("<3B", *colors[i]))
        for a, b, c in faces:
            f.write(struct.pack("<B3i", 3, a, b, c))


def write_png(path, w, h, pixel):
    rows = b"".join(b"\x00" + bytes(c for x in range(w) for c in pixel(x, y)) for y in range(h))
    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


def torus(R, r, rings, segs):
    verts, cols, faces = [], [], []
    for i in range(rings):
        u = 2 * math.pi * i / rings
        for j in range(segs):
            v = 2 * math.pi * j / segs
            verts.append(((R + r * math.cos(v)) * math.cos(u), (R + r * math.cos(v)) * math.sin(u), r * math.sin(v)))
            cols.append((int(127 + 120 * math.cos(u)), int(127 + 120 * math.sin(u)), 200))
    idx = lambda i, j: (i % rings) * segs + (j % segs)
    for i in range(rings):
        for j in range(segs):
            faces += [(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)), (idx(i, j), idx(i + 1, j + 1), idx(i, j + 1))]
    return verts, faces, cols


def sphere(radius, rings, segs):
    verts, cols, faces = [(0, 0, radius)], [(230, 80, 60)], []
    for r in range(1, rings):
        th = math.pi * r / rings
        for s in range(segs):
            ph = 2 * math.pi * s / segs
            verts.append((radius * math.sin(th) * math.cos(ph), radius * math.sin(th) * math.sin(ph), radius * math.cos(th)))
            cols.append((230, int(80 + 150 * r / rings), 60))
    verts.append((0, 0, -radius))
    cols.append((230, 230, 60))
    south = len(verts) - 1
    ring = lambda r, s: 1 + (r - 1) * segs + (s % segs)
    for s in range(segs):
        faces.append((0, ring(1, s), ring(1, s + 1)))
    for r in range(1, rings - 1):
        for s in range(segs):
            faces += [(ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)), (ring(r, s), ring(r + 1, s + 1), ring(r, s + 1))]
    for s in range(segs):
        faces.append((south, ring(rings - 1, s + 1), ring(rings - 1, s)))
    return verts, faces, cols


def cone(radius, height, segs):
    verts = [(0, 0, height), (0, 0, 0)] + [(radius * math.cos(2 * math.pi * s / segs), radius * math.sin(2 * math.pi * s / segs), 0) for s in range(segs)]
    faces = []
    for s in range(segs):
        a, b = 2 + s, 2 + (s + 1) % segs
        faces += [(0, a, b), (1, b, a)]
    return verts, faces


def textured_box_obj(path, size, n):
    """A box of n x n quads per face, each face mapped over the whole texture."""
    hx, hy, hz = (s / 2 for s in size)
    X, Y, Z = (size[0], 0, 0), (0, size[1], 0), (0, 0, size[2])
    faces_spec = [((-hx, -hy, -hz), Y, X), ((-hx, -hy, hz), X, Y), ((-hx, -hy, -hz), X, Z),
                  ((-hx, hy, -hz), Z, X), ((-hx, -hy, -hz), Z, Y), ((hx, -hy, -hz), Y, Z)]
    lines = ["# gtforge demo model (metres)", "mtllib box.mtl", "usemtl box"]
    vts, tris = [], []
    for origin, du, dv in faces_spec:
        base = len(vts)
        for j in range(n + 1):
            for i in range(n + 1):
                p = tuple(origin[k] + du[k] * i / n + dv[k] * j / n for k in range(3))
                vts.append((p, (i / n, j / n)))
        for j in range(n):
            for i in range(n):
                a = base + j * (n + 1) + i
                tris += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    lines += [f"v {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}" for p, _ in vts]
    lines += [f"vt {t[0]:.6f} {t[1]:.6f}" for _, t in vts]
    lines += [f"f {a + 1}/{a + 1} {b + 1}/{b + 1} {c + 1}/{c + 1}" for a, b, c in tris]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(os.path.dirname(path), "box.mtl"), "w") as f:
        f.write("newmtl box\nKd 1.0 1.0 1.0\nmap_Kd box_texture.png\n")
    def pixel(x, y):  # a 4x4 checker with a red top-left quarter: orientation is visible
        if x < 64 and y < 64:
            return (220, 40, 40)
        return (240, 240, 240) if ((x // 32) + (y // 32)) % 2 == 0 else (40, 90, 200)
    write_png(os.path.join(os.path.dirname(path), "box_texture.png"), 128, 128, pixel)


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    v, f, c = torus(0.06, 0.02, 200, 100)
    write_ply(os.path.join(OUT, "torus.ply"), v, f, c)
    v, f, c = sphere(0.045, 90, 180)
    write_ply(os.path.join(OUT, "sphere.ply"), v, f, c)
    v, f = cone(0.035, 0.09, 64)
    write_ply(os.path.join(OUT, "cone.ply"), v, f)
    textured_box_obj(os.path.join(OUT, "box.obj"), (0.10, 0.07, 0.05), 16)
    print("wrote", sorted(os.listdir(OUT)))
