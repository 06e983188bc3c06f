#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz harnesses (tests/fuzz/corpus/<harness>/): small valid and
nearly valid inputs of every feature each reader has. Run from anywhere; it rewrites the seeds."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_Q = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 4, 7, 3)]
TET_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TET_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def write(harness, name, data):
    folder = os.path.join(HERE, "corpus", harness)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


def off():
    v = "".join(f"{x} {y} {z}\n" for x, y, z in CUBE_V)
    f = "".join("4 " + " ".join(map(str, q)) + "\n" for q in CUBE_Q)
    write("off", "cube.off", f"OFF\n8 6 12\n{v}{f}")
    write("off", "coff-comments.off",
          "COFF 4 4 0 # counts on the keyword line\n# comment\n" +
          "".join(f"{x} {y} {z} 255 0 0 255\n" for x, y, z in TET_V) +
          "".join("3 " + " ".join(map(str, t)) + " 1 2 3\n" for t in TET_F))
    write("off", "noff.off", "NOFF\n4 4 0\n" + "".join(f"{x}.5e-1 {y} {z} 0 0 1\n" for x, y, z in TET_V) +
          "".join("3 " + " ".join(map(str, t)) + "\n" for t in TET_F))
    write("off", "no-keyword.off", "4 4 6\n" + "".join(f"{x} {y} {z}\n" for x, y, z in TET_V) +
          "".join("3 " + " ".join(map(str, t)) + "\n" for t in TET_F))
    write("off", "bad-index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")


def facet_normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    w = [c[i] - a[i] for i in range(3)]
    return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])


def stl_binary(header, zero_normals=False):
    data = header.ljust(80, b"\0")[:80] + struct.pack("<I", len(TET_F))
    for t in TET_F:
        a, b, c = (TET_V[i] for i in t)
        n = (0, 0, 0) if zero_normals else facet_normal(a, b, c)
        data += struct.pack("<12fH", *n, *a, *b, *c, 0)
    return data


def stl():
    text = "solid tet\n"
    for t in TET_F:
        a, b, c = (TET_V[i] for i in t)
        n = facet_normal(a, b, c)
        text += f" facet normal {n[0]} {n[1]} {n[2]}\n  outer loop\n"
        text += "".join(f"   vertex {p[0]} {p[1]} {p[2]}\n" for p in (a, b, c))
        text += "  endloop\n endfacet\n"
    write("stl", "tet-ascii.stl", text + "endsolid tet\n")
    write("stl", "tet-ascii-upper.stl", (text + "endsolid tet\n").upper())
    write("stl", "tet-binary.stl", stl_binary(b"graspq seed"))
    write("stl", "tet-binary-solid-header.stl", stl_binary(b"solid exported by CAD", zero_normals=True))
    write("stl", "tet-binary-truncated.stl", stl_binary(b"graspq seed")[:-20])


def obj():
    v = "".join(f"v {x} {y} {z}\n" for x, y, z in CUBE_V)
    write("obj", "cube.obj", "# cube\nmtllib x.mtl\no cube\n" + v + "vn 0 0 1\nvt 0 0\ns off\n" +
          "".join("f " + " ".join(f"{i + 1}/1/1" for i in q) + "\n" for q in CUBE_Q))
    write("obj", "relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nf 1//1 2//1 -1//1\n"
          "f 1 \\\n 3 4\nf 2 3 4\nl 1 2\n")
    write("obj", "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")


def ply_header(fmt, vertex_props, count_type="uchar", index_type="int", extra=""):
    props = "".join(f"property {t} {n}\n" for t, n in vertex_props)
    return (f"ply\nformat {fmt} 1.0\ncomment seed\nelement vertex 4\n{props}"
            f"element face 4\nproperty list {count_type} {index_type} vertex_indices\n{extra}end_header\n")


def ply():
    ascii_body = "".join(f"{x} {y} {z}\n" for x, y, z in TET_V) + "".join("3 " + " ".join(map(str, t)) + "\n" for t in TET_F)
    write("ply", "tet-ascii.ply", ply_header("ascii", [("float", "x"), ("float", "y"), ("float", "z")]) + ascii_body)
    # Extra properties, another order, double and ushort, uint counts, an edge element.
    header = ("ply\nformat ascii 1.0\nelement vertex 4\nproperty uchar red\nproperty double z\nproperty double x\n"
              "property float confidence\nproperty double y\nelement face 4\nproperty list uint ushort vertex_index\n"
              "property uchar flags\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n")
    body = "".join(f"7 {z} {x} 0.5 {y}\n" for x, y, z in TET_V) + "".join("3 " + " ".join(map(str, t)) + " 0\n" for t in TET_F)
    write("ply", "tet-ascii-extra.ply", header + body + "0 1\n")
    for fmt, e in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
        data = ply_header(fmt, [("float", "x"), ("float", "y"), ("float", "z")]).encode()
        for p in TET_V:
            data += struct.pack(e + "3f", *p)
        for t in TET_F:
            data += struct.pack(e + "B3i", 3, *t)
        write("ply", f"tet-{fmt}.ply", data)
    data = ply_header("binary_little_endian", [("double", "x"), ("double", "y"), ("double", "z"), ("uchar", "alpha")],
                      count_type="ushort", index_type="uint").encode()
    for p in TET_V:
        data += struct.pack("<3dB", *p, 255)
    for t in TET_F:
        data += struct.pack("<H3I", 3, *t)
    write("ply", "tet-binary-double.ply", data)
    strips = ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
              "element tristrips 1\nproperty list int int vertex_indices\nend_header\n" +
              "".join(f"{x} {y} {z}\n" for x, y, z in TET_V) + "6 0 1 2 3 -1 0\n")
    write("ply", "tristrips.ply", strips)


def grasps():
    good = '{"id": "g0", "contacts": [{"position": [0.03, 0, 0], "normal": [1, 0, 0]}, ' \
           '{"position": [-0.03, 0, 0], "normal": [-1, 0, 0]}], "friction": 0.5, "cone_edges": 8}\n'
    write("grasp_line", "good.jsonl", good + '{"id": 7, "contacts": [{"position": [0, 0.02, 0]}]}\n')
    write("grasp_line", "bad.jsonl", '{"id": "x", "contacts": []}\n{not json\n[1]\n'
          '{"contacts": [{"position": [1e20, 0, 0], "normal": [1, 0, 0]}], "friction": 1e300}\n')
    write("grasp_line", "utf8.jsonl", b'{"id": "caf\xc3\xa9", "contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1]}]}\n'
          b'{"id": "\xff", "contacts": []}\n')


def tws():
    write("task_wrench", "box.tws", "# fx fy fz tx ty tz\n1 0 0 0 0 0\n-1 0 0 0 0 0\n0 1 0 0 0 0\n0, -1, 0, 0, 0, 0\n"
          "0\t0\t1\t0\t0\t0\n0 0 -1 0 0 +0.5e-3\n")
    write("task_wrench", "bad.tws", "1 2 3\n1 2 3 4 5 nan\n")


def evaluate():
    write("evaluate", "two-contacts", bytes([1, 1, 5, 1, 1, 0x7f, 0xff, 1, 0, 0, 1, 0, 0, 1, 0xff, 0xff, 1, 0x7f, 0xff,
                                             1, 0x7f, 0xff, 1, 0, 0, 1, 0x7f, 0xff, 1, 0x7f, 0xff]))
    write("evaluate", "four-contacts", bytes(range(1, 120)))
    write("evaluate", "raw-doubles", bytes([0, 3, 4, 0]) + b"\0" + struct.pack(">d", 1e20) + bytes(60))


off()
stl()
obj()
ply()
grasps()
tws()
evaluate()
