#!/usr/bin/env python3
"""Writes the binary test files of tests/data/io (PLY and STL, good and bad).

The text files next to them are written by hand; binary ones are easier to
get exactly right from a script. Deterministic: run it again and git shows
no change.  Usage: python3 make_binary.py  (from any directory)
"""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
          (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4),
              (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
CUBE_TRIS = []
for q in CUBE_QUADS:
    CUBE_TRIS += [(q[0], q[1], q[2]), (q[0], q[2], q[3])]


def write(rel, data):
    path = os.path.join(HERE, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def header(fmt, lines):
    return ("ply\nformat %s 1.0\n" % fmt + "".join(l + "\n" for l in lines) +
            "end_header\n").encode("ascii")


# ---- good PLY ---------------------------------------------------------------

def cube_le():
    """x double, y float, z int; an element with lists between vertex and
    face; a face list with ushort counts and uint indices, a label and a
    list of chars after it."""
    h = header("binary_little_endian", [
        "comment odd types everywhere",
        "element vertex 8",
        "property double x", "property float y", "property int z",
        "property uchar alpha",
        "element material 2",
        "property list uchar float coeffs", "property ushort id",
        "element face 6",
        "property list ushort uint vertex_indices",
        "property uint label",
        "property list int char junk"])
    b = b""
    for (x, y, z) in CUBE_V:
        b += struct.pack("<dfiB", x, y, z, 200)
    b += struct.pack("<B3fH", 3, 0.5, 1.5, 2.5, 7)
    b += struct.pack("<BH", 0, 8)
    for i, q in enumerate(CUBE_QUADS):
        b += struct.pack("<H4I", 4, *q) + struct.pack("<I", 10 + i)
        b += struct.pack("<i", 2) + b"\x01\x02"
    return h + b


def cube_be():
    """Big endian; an element before the vertices with a list of doubles;
    the indices under the name vertex_index, int counts and short items."""
    h = header("binary_big_endian", [
        "element extra 1",
        "property list uint double values",
        "element vertex 8",
        "property float x", "property float y", "property float z",
        "element face 12",
        "property list int short vertex_index"])
    b = struct.pack(">I2d", 2, 1.25, -2.5)
    for v in CUBE_V:
        b += struct.pack(">3f", *v)
    for t in CUBE_TRIS:
        b += struct.pack(">i3h", 3, *t)
    return h + b


# ---- good STL ---------------------------------------------------------------

def stl_binary(head, tris=CUBE_TRIS, count=None, extra=b"", cut=None, coord=None):
    h = head.ljust(80, b"\0")[:80]
    n = len(tris) if count is None else count
    b = h + struct.pack("<I", n)
    for i, t in enumerate(tris):
        pts = [CUBE_V[k] for k in t]
        flat = [c for p in pts for c in p]
        if coord is not None and i == coord[0]:
            flat[coord[1]] = coord[2]
        b += struct.pack("<12fH", 0, 0, 0, *flat, 0)
    b += extra
    return b if cut is None else b[:cut]


def stl_ascii(name="cube", tris=CUBE_TRIS):
    s = "solid %s\n" % name
    for t in tris:
        s += "  facet normal 0 0 0\n    outer loop\n"
        for k in t:
            s += "      vertex %g %g %g\n" % CUBE_V[k]
        s += "    endloop\n  endfacet\n"
    s += "endsolid %s\n" % name
    return s.encode("ascii")


def main():
    write("good/cube_le.ply", cube_le())
    write("good/cube_be.ply", cube_be())
    write("good/cube_bin.stl", stl_binary(b"binary cube"))
    write("good/cube_bin_solid.stl", stl_binary(b"solid cube written by a CAD tool"))
    write("good/cube_ascii.stl", stl_ascii())
    write("good/two_solids.stl", stl_ascii("a", CUBE_TRIS[:6]) + stl_ascii("b", CUBE_TRIS[6:]))

    # ---- bad PLY ------------------------------------------------------------
    vtx = "element vertex 8\nproperty float x\nproperty float y\nproperty float z"
    verts = b"".join(struct.pack("<3f", *v) for v in CUBE_V)
    quads = b"".join(struct.pack("<B4i", 4, *q) for q in CUBE_QUADS)
    face4 = ["element face 6", "property list uchar int vertex_indices"]
    # the face lists are longer than the minimum the header check assumes,
    # so the data runs out while the faces are read
    write("bad/ply_le_truncated_in_faces.ply",
          header("binary_little_endian", vtx.split("\n") + face4) + verts + quads[:-10])
    write("bad/ply_le_count_exceeds_bytes.ply",
          header("binary_little_endian", ["element vertex 1000000", "property float x",
                                          "property float y", "property float z"] + face4) + verts + quads)
    bad_idx = bytearray(quads)
    struct.pack_into("<i", bad_idx, 1 + 4 * 2, 8)  # first face, third index -> 8 of 8
    write("bad/ply_le_index_out_of_range.ply",
          header("binary_little_endian", vtx.split("\n") + face4) + verts + bytes(bad_idx))
    neg = header("binary_big_endian", ["element vertex 8", "property float x", "property float y",
                                       "property float z", "element face 1",
                                       "property list char int vertex_indices"])
    neg += b"".join(struct.pack(">3f", *v) for v in CUBE_V) + struct.pack(">b3i", -1, 0, 1, 2)
    write("bad/ply_be_negative_list_count.ply", neg)
    nanv = bytearray(verts)
    struct.pack_into("<f", nanv, 12 * 5 + 4, float("nan"))
    write("bad/ply_le_nan.ply", header("binary_little_endian", vtx.split("\n") + face4) + bytes(nanv) + quads)
    write("bad/ply_le_trailing_data.ply",
          header("binary_little_endian", vtx.split("\n") + face4) + verts + quads + b"MORE FACES")
    two = header("binary_little_endian", vtx.split("\n") + ["element face 1",
                                                           "property list uchar int vertex_indices"])
    write("bad/ply_le_two_vertex_face.ply", two + verts + struct.pack("<B2i", 2, 0, 1) + b"\0" * 4)
    huge = header("binary_little_endian", ["element blob 1", "property list uint double data"] +
                  vtx.split("\n") + face4)
    write("bad/ply_le_huge_list.ply", huge + struct.pack("<I", 0xFFFFFFFF) + verts + quads)
    write("bad/ply_le_vertex_count_2pow32_minus_1.ply",
          header("binary_little_endian", ["element vertex 4294967295", "property float x",
                                          "property float y", "property float z"] + face4) + verts + quads)
    poly = header("binary_little_endian", vtx.split("\n") + ["element face 1",
                                                            "property list uint int vertex_indices"])
    write("bad/ply_le_polygon_limit.ply", poly + verts + struct.pack("<I", 70000) + b"\0" * 64)

    # ---- bad STL --------------------------------------------------------------
    write("bad/stl_count_2pow32_minus_1.stl", stl_binary(b"binary", count=0xFFFFFFFF))
    write("bad/stl_truncated.stl", stl_binary(b"binary", cut=84 + 50 * 5 + 20))
    write("bad/stl_extra_bytes.stl", stl_binary(b"binary", count=11))
    write("bad/stl_short_header.stl", b"binary header cut short".ljust(40, b"\0"))
    write("bad/stl_nan.stl", stl_binary(b"binary", coord=(3, 4, float("nan"))))
    write("bad/stl_solid_header_wrong_count.stl", stl_binary(b"solid but binary", count=100))
    write("bad/stl_empty_binary.stl", stl_binary(b"no triangles", tris=[]))

    # ---- garbage --------------------------------------------------------------
    rng = random.Random(20240607)
    junk = bytes(rng.randrange(256) for _ in range(3000))
    write("bad/garbage.bin", junk)
    write("bad/obj_binary_garbage.obj", junk)
    write("bad/ply_binary_garbage.ply", junk)


if __name__ == "__main__":
    main()
