#!/usr/bin/env python3
"""Writes the hostile input files of tests/hostile and their MANIFEST.tsv.

Each file is a way a mesh file can go wrong: lying counts, out-of-range and
relative indices, numbers that are not numbers, truncation, binary garbage,
encodings, extreme geometry. The manifest gives the outcome each must have,
in the shape of ../shared/data/hostile/MANIFEST.tsv:

    file  format  what_is_wrong  expected  input_faces  ref

expected is must-reject-with-error, load-ok-with-fixups (input_faces is the
number of triangles after fan triangulation, or of labels for .seg) or
must-decompose-without-crash. ref names a public report of the same class of
problem where one is known, else "-".

Deterministic: run it again and git shows no change.
Usage: python3 tests/hostile/make_hostile.py   (from any directory)
"""
import math
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
REJECT, FIXUP, DECOMPOSE = "must-reject-with-error", "load-ok-with-fixups", "must-decompose-without-crash"

CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
CUBE_TRIS = [t for q in CUBE_QUADS for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]

entries = []


def add(name, fmt, what, expected, faces, ref, data):
    for field in (name, fmt, what, expected, ref):
        assert "\t" not in field and ";" not in field and "\\" not in field and "\n" not in field, field
    if isinstance(data, str):
        data = data.encode("latin-1")
    entries.append((name, fmt, what, expected, "-" if faces is None else str(faces), ref, data))


# ---- building blocks ----------------------------------------------------------

def obj_v(verts=CUBE_V):
    return "".join("v %s %s %s\n" % tuple(repr(c) if isinstance(c, float) else str(c) for c in v) for v in verts)


def obj_f(tris, base=1):
    return "".join("f " + " ".join(str(i + base) for i in t) + "\n" for t in tris)


CUBE_OBJ = obj_v() + obj_f(CUBE_TRIS)


def off_text(verts, faces, head="OFF\n"):
    s = head + "%d %d 0\n" % (len(verts), len(faces))
    s += "".join("%s %s %s\n" % v for v in verts)
    s += "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in faces)
    return s


def ply_head(fmt, lines):
    return ("ply\nformat %s 1.0\n" % fmt + "".join(l + "\n" for l in lines) + "end_header\n").encode("ascii")


PLY_VERT = ["element vertex 8", "property float x", "property float y", "property float z"]
PLY_FACE = ["element face 12", "property list uchar int vertex_indices"]


def ply_bin(endian, verts=CUBE_V, tris=CUBE_TRIS, vfmt="3f", ffmt="B3i", vhead=None, fhead=None, tail=b""):
    e = "<" if endian == "le" else ">"
    fmt = "binary_little_endian" if endian == "le" else "binary_big_endian"
    vh = vhead or ["element vertex %d" % len(verts)] + PLY_VERT[1:]
    fh = fhead or ["element face %d" % len(tris), PLY_FACE[1]]
    b = ply_head(fmt, vh + fh)
    for v in verts:
        b += struct.pack(e + vfmt, *v)
    for t in tris:
        b += struct.pack(e + ffmt, len(t), *t)
    return b + tail


def ply_ascii(verts=CUBE_V, faces=CUBE_TRIS, extra_head=None, body_extra=""):
    h = ply_head("ascii", ["element vertex %d" % len(verts)] + PLY_VERT[1:] +
                 ["element face %d" % len(faces), PLY_FACE[1]] + (extra_head or []))
    s = "".join("%s %s %s\n" % v for v in verts)
    s += "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in faces)
    return h + (s + body_extra).encode("latin-1")


def stl_bin(tris=None, pts=CUBE_V, count=None, header=b"binary STL", extra=b"", cut=None, override=None):
    tris = CUBE_TRIS if tris is None else tris
    n = len(tris) if count is None else count
    b = header.ljust(80, b"\0")[:80] + struct.pack("<I", n)
    for i, t in enumerate(tris):
        flat = [c for k in t for c in pts[k]]
        normal = [0.0, 0.0, 0.0]
        if override and i == override[0]:
            if override[1] < 0:
                normal = [override[2]] * 3
            else:
                flat[override[1]] = override[2]
        b += struct.pack("<12fH", *normal, *flat, 0)
    b += extra
    return b if cut is None else b[:cut]


def stl_ascii(tris=None, pts=CUBE_V, name="cube", vertex_fmt="%r %r %r", facet_hook=None):
    tris = CUBE_TRIS if tris is None else tris
    s = "solid %s\n" % name
    for i, t in enumerate(tris):
        body = ["  facet normal 0 0 0", "    outer loop"]
        body += ["      vertex " + vertex_fmt % tuple(float(c) for c in pts[k]) for k in t]
        body += ["    endloop", "  endfacet"]
        if facet_hook:
            body = facet_hook(i, body)
        s += "\n".join(body) + "\n"
    return s + "endsolid %s\n" % name


# ---- OBJ ------------------------------------------------------------------------

def rand_bytes(seed, n):
    rng = random.Random(seed)
    return bytes(rng.randrange(256) for _ in range(n))


def make_obj():
    add("obj_index_far_out_of_range.obj", "obj", "face references vertex 100 of 8", REJECT, None,
        "Twinklebear/tobj#18", CUBE_OBJ + "f 1 2 100\n")
    add("obj_relative_index_before_first.obj", "obj", "relative index -9 with 8 vertices defined",
        REJECT, None, "tinyobjloader/tinyobjloader#358", obj_v() + "f -1 -2 -9\n")
    add("obj_relative_index_forward.obj", "obj", "relative index -1 before any vertex exists", REJECT,
        None, "tinyobjloader/tinyobjloader#358", "f -1 -2 -3\n" + obj_v())
    add("obj_index_zero.obj", "obj", "index 0 (OBJ counts from 1)", REJECT, None,
        "cnr-isti-vclab/vcglib#90", obj_v() + "f 0 1 2\n")
    add("obj_index_2pow32_plus_1.obj", "obj", "index 4294967297 wraps to 1 in 32 bits", REJECT, None,
        "-", obj_v() + "f 1 2 4294967297\n")
    add("obj_index_minus_2pow31.obj", "obj", "relative index -2147483648", REJECT, None,
        "tinyobjloader/tinyobjloader#358", obj_v() + "f 1 2 -2147483648\n")
    add("obj_index_int64_overflow.obj", "obj", "index with 30 digits", REJECT, None, "-",
        obj_v() + "f 1 2 " + "9" * 30 + "\n")
    add("obj_texcoord_index_out_of_range.obj", "obj", "vt index 100 with 3 vt", REJECT, None,
        "google/draco#1199", obj_v() + "vt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/100\n")
    add("obj_normal_index_out_of_range.obj", "obj", "vn index 999999 with 1 vn", REJECT, None,
        "PointCloudLibrary/pcl#6448", obj_v() + "vn 0 0 1\nf 1//1 2//1 3//999999\n")
    add("obj_normal_index_zero.obj", "obj", "vn index 0", REJECT, None, "assimp/assimp#1512",
        obj_v() + "vn 0 0 1\nf 1//0 2//1 3//1\n")
    for name, tok, what in [("nan", "nan", "coordinate 'nan'"), ("inf", "inf", "coordinate 'inf'"),
                            ("minus_infinity", "-Infinity", "coordinate '-Infinity'"),
                            ("overflow_1e309", "1e309", "coordinate 1e309 overflows a double"),
                            ("overflow_long_exponent", "1e99999999999999999999", "exponent of 20 digits")]:
        add("obj_coordinate_%s.obj" % name, "obj", what, REJECT, None,
            "zeux/meshoptimizer#1078" if name == "nan" else "-",
            "v 0 0 0\nv 1 0 0\nv 0 %s 0\nf 1 2 3\n" % tok)
    add("obj_hex_float.obj", "obj", "C99 hex float 0x1p3", REJECT, None, "-", "v 0x1p3 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    add("obj_decimal_comma.obj", "obj", "decimal comma as a locale would write it", REJECT, None,
        "clover-moe/mm3d#159", "v 0,5 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    add("obj_face_one_vertex.obj", "obj", "face with one vertex", REJECT, None, "-", obj_v() + "f 1\n")
    add("obj_face_two_vertices.obj", "obj", "face with two vertices", REJECT, None, "-", obj_v() + "f 1 2\n")
    add("obj_face_empty.obj", "obj", "bare 'f'", REJECT, None, "-", obj_v() + "f\n")
    add("obj_vertex_two_coordinates.obj", "obj", "vertex with two coordinates", REJECT, None, "-",
        "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    add("obj_all_zero_bytes.obj", "obj", "4 KiB of NUL bytes", REJECT, None, "-", b"\0" * 4096)
    add("obj_random_bytes.obj", "obj", "8 KiB of random bytes", REJECT, None, "-", rand_bytes(1, 8192))
    add("obj_utf16le.obj", "obj", "the cube encoded as UTF-16LE with a BOM", REJECT, None, "-",
        b"\xff\xfe" + CUBE_OBJ.encode("utf-16-le"))
    add("obj_bom_crlf.obj", "obj", "UTF-8 BOM and CRLF line ends", FIXUP, 12, "tinyobjloader/tinyobjloader#394",
        b"\xef\xbb\xbf" + CUBE_OBJ.replace("\n", "\r\n").encode())
    add("obj_cr_only_line_ends.obj", "obj", "classic Mac CR line ends (issue 18: read, CR ends a line)", FIXUP, 12, "-",
        CUBE_OBJ.replace("\n", "\r"))
    add("obj_no_final_newline_on_vertex.obj", "obj", "faces first and the last vertex line without a newline",
        FIXUP, 12, "assimp/assimp#1415", obj_f(CUBE_TRIS) + obj_v().rstrip("\n"))
    add("obj_tabs_and_trailing_blanks.obj", "obj", "tabs between tokens and blanks at line ends", FIXUP, 12,
        "-", CUBE_OBJ.replace(" ", "\t").replace("\n", " \t \n"))
    add("obj_quads.obj", "obj", "quads to fan-triangulate", FIXUP, 12, "-",
        obj_v() + "".join("f %d %d %d %d\n" % tuple(i + 1 for i in q) for q in CUBE_QUADS))
    ring = [(round(1000 * math.cos(2 * 3.141592653589793 * k / 1000)) / 1000.0,
             round(1000 * math.sin(2 * 3.141592653589793 * k / 1000)) / 1000.0, 0.0)
            for k in range(1000)]
    add("obj_polygon_1000_vertices.obj", "obj", "one 1000-gon", FIXUP, 998, "-",
        obj_v(ring) + "f " + " ".join(str(i + 1) for i in range(1000)) + "\n")
    add("obj_polygon_over_limit.obj", "obj", "a face of 70000 corners, above max_polygon_vertices", REJECT,
        None, "-", obj_v() + "f " + " ".join(str(1 + i % 8) for i in range(70000)) + "\n")
    add("obj_mixed_corner_forms.obj", "obj", "v, v/vt, v//vn, v/vt/vn and relative forms mixed", FIXUP, 12, "-",
        obj_v() + "vt 0 0\nvn 0 0 1\n" + "".join(
            "f %d/1 %d//1 %d/1/1\n" % tuple(i + 1 for i in t) if k % 2 else
            "f %d %d %d\n" % tuple(i - 8 for i in t) for k, t in enumerate(CUBE_TRIS)))
    add("obj_line_over_1mib.obj", "obj", "a comment line of 1.5 MiB (issue 18: skipped, no data)", FIXUP, 12,
        "-", obj_v() + "#" + "x" * (3 << 19) + "\n" + obj_f(CUBE_TRIS))
    add("obj_only_comments.obj", "obj", "nothing but comments and blank lines", REJECT, None, "-",
        "# one\n\n   \n# two\n")
    add("obj_empty.obj", "obj", "empty file", REJECT, None, "-", "")
    add("obj_vertices_no_faces.obj", "obj", "a point cloud: vertices and no face", REJECT, None,
        "MeshInspector/MeshLib#5297", obj_v())
    add("obj_keyword_glued_to_number.obj", "obj", "'v1 0 0' would drop a vertex and shift every index",
        REJECT, None, "-", "v 0 0 0\nv1 0 0\nv 0 1 0\nf 1 2 3\n")
    add("obj_line_continuation.obj", "obj", "backslash line continuation (issue 18: one statement)", FIXUP, 1, "-",
        obj_v() + "f 1 2 \\\n3\n")
    add("obj_nul_inside_line.obj", "obj", "a NUL byte inside a vertex line", REJECT, None, "-",
        "v 0 0 0\nv 1 0\0 0\nv 0 1 0\nf 1 2 3\n")
    add("obj_too_many_vertex_values.obj", "obj", "a vertex line with 9 values", REJECT, None, "-",
        "v 0 0 0 1 2 3 4 5 6\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    add("obj_degenerate_faces.obj", "obj", "faces with a repeated vertex and a collinear face", FIXUP, 15, "-",
        CUBE_OBJ + "f 1 1 2\nf 3 3 3\nv 2 0 0\nf 1 2 9\n")
    add("obj_duplicate_faces.obj", "obj", "every face twice, once reversed", FIXUP, 24, "-",
        CUBE_OBJ + obj_f([(t[2], t[1], t[0]) for t in CUBE_TRIS]))
    add("obj_unknown_statements.obj", "obj", "statements of other OBJ extensions to ignore", FIXUP, 12, "-",
        "mtllib a.mtl\nfoo bar\ncstype bezier\nusemap x\n" + CUBE_OBJ + "l 1 2\np 3\nend\n")
    add("obj_vertex_w_and_colours.obj", "obj", "vertices with w, with rgb and with rgba", FIXUP, 12, "-",
        "".join("v %d %d %d%s\n" % (v + ([" 1.0", " 0.5 0.5 0.5", " 1 0 0 1"][i % 3],))
                for i, v in enumerate(CUBE_V)) + obj_f(CUBE_TRIS))
    add("obj_long_digit_strings.obj", "obj", "coordinates with 400 digits", FIXUP, 12, "-",
        "".join("v %s %s %s\n" % tuple(("%d." % c) + "0" * 400 + "1" for c in v) for v in CUBE_V) +
        obj_f(CUBE_TRIS))
    add("obj_negative_zero_and_signs.obj", "obj", "-0, +1, 1., .5 forms", FIXUP, 12, "-",
        "".join("v %s %s %s\n" % tuple({0: "-0", 1: "+1."}[c] for c in v) for v in CUBE_V) + obj_f(CUBE_TRIS))
    # geometry trouble: the file is fine, the mesh is not
    add("geo_huge_coordinates.obj", "obj", "a cube scaled to 1e300", DECOMPOSE, 12, "-",
        obj_v([tuple(c * 1e300 for c in v) for v in CUBE_V]) + obj_f(CUBE_TRIS))
    add("geo_near_double_max.obj", "obj", "coordinates at +-1.7e308", DECOMPOSE, 12, "-",
        obj_v([tuple((2 * c - 1) * 1.7e308 for c in v) for v in CUBE_V]) + obj_f(CUBE_TRIS))
    add("geo_tiny_coordinates.obj", "obj", "a cube scaled to 1e-300", DECOMPOSE, 12, "-",
        obj_v([tuple(c * 1e-300 for c in v) for v in CUBE_V]) + obj_f(CUBE_TRIS))
    add("geo_subnormal_coordinates.obj", "obj", "a cube of subnormal coordinates", DECOMPOSE, 12, "-",
        obj_v([tuple(c * 5e-320 for c in v) for v in CUBE_V]) + obj_f(CUBE_TRIS))
    add("geo_coincident_100_vertices.obj", "obj", "a 10x10 grid with every vertex at one point", DECOMPOSE,
        162, "svenstaro/bvh#44",
        obj_v([(0.25, 0.25, 0.25)] * 100) +
        obj_f([t for y in range(9) for x in range(9)
               for t in ((y * 10 + x, y * 10 + x + 1, y * 10 + x + 11), (y * 10 + x, y * 10 + x + 11, y * 10 + x + 10))]))
    add("geo_sliver_1e-9.obj", "obj", "a box 1e-9 thick", DECOMPOSE, 12, "-",
        obj_v([(v[0], v[1], v[2] * 1e-9) for v in CUBE_V]) + obj_f(CUBE_TRIS))
    fan_v = [(0, 0, -1), (0, 0, 1)] + [(math.cos(k * 0.7), math.sin(k * 0.7), 0)
                                       for k in range(5)]
    add("geo_nonmanifold_edge_5_faces.obj", "obj", "five triangles on one edge", DECOMPOSE, 5,
        "wildmeshing/wildmeshing-toolkit#964", obj_v(fan_v) + obj_f([(0, 1, k) for k in range(2, 7)]))
    cones = [(0, 0, 0)]
    tris = []
    for s in (1, -1):
        base = len(cones)
        cones += [(math.cos(k * 1.2566), math.sin(k * 1.2566), s) for k in range(5)]
        tris += [(0, base + k, base + (k + 1) % 5) if s > 0 else (0, base + (k + 1) % 5, base + k) for k in range(5)]
    add("geo_pinched_vertex.obj", "obj", "two cones touching at their tips", DECOMPOSE, 10, "-",
        obj_v(cones) + obj_f(tris))
    mob = []
    for k in range(12):
        a = 2 * 3.141592653589793 * k / 12
        for w in (-0.3, 0.3):
            mob.append((round((1 + w * math.cos(a / 2)) * math.cos(a), 9),
                        round((1 + w * math.cos(a / 2)) * math.sin(a), 9),
                        round(w * math.sin(a / 2), 9)))
    mtris = []
    for k in range(12):
        a0, a1 = 2 * k, 2 * k + 1
        if k < 11:
            b0, b1 = 2 * k + 2, 2 * k + 3
        else:
            b0, b1 = 1, 0  # the half twist
        mtris += [(a0, b0, b1), (a0, b1, a1)]
    add("geo_mobius_strip.obj", "obj", "a Moebius strip: non-orientable", DECOMPOSE, 24, "-",
        obj_v(mob) + obj_f(mtris))
    flipped = [t if i % 3 else (t[0], t[2], t[1]) for i, t in enumerate(CUBE_TRIS)]
    add("geo_inconsistent_orientation.obj", "obj", "a cube with every third face reversed", DECOMPOSE, 12, "-",
        obj_v() + obj_f(flipped))
    add("geo_single_triangle.obj", "obj", "one triangle", DECOMPOSE, 1, "-", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    add("geo_1000_separate_triangles.obj", "obj", "1000 triangles sharing nothing", DECOMPOSE, 1000, "-",
        "".join("v %d 0 0\nv %d.5 1 0\nv %d 0 1\n" % (i, i, i) for i in range(1000)) +
        obj_f([(3 * i, 3 * i + 1, 3 * i + 2) for i in range(1000)]))
    hub = [(0, 0, 0)] + [(round(math.cos(k * 2 * 3.141592653589793 / 20000), 9),
                          round(math.sin(k * 2 * 3.141592653589793 / 20000), 9), 0.1)
                         for k in range(20000)]
    add("geo_hub_vertex_20000_faces.obj", "obj", "one vertex shared by 20000 triangles", DECOMPOSE, 20000, "-",
        obj_v(hub) + obj_f([(0, 1 + k, 1 + (k + 1) % 20000) for k in range(20000)]))
    add("geo_100000_copies_of_one_triangle.obj", "obj", "one triangle repeated 100000 times", DECOMPOSE, 100000,
        "-", "v 0 0 0\nv 1 0 0\nv 0 1 0\n" + "f 1 2 3\n" * 100000)
    # added with the robustness tests (docs/robustness.md)
    two = CUBE_V + [(x + 1, y + 1, z + 1) for x, y, z in CUBE_V]
    add("geo_two_cubes_share_vertex.obj", "obj", "two closed cubes touching at one corner", DECOMPOSE, 24, "-",
        obj_v(two) + obj_f(CUBE_TRIS + [(a + 8, b + 8, c + 8) for a, b, c in CUBE_TRIS]))
    nu, nv = 40, 12
    kv, kt = [], []
    for i in range(nu):
        for j in range(nv):
            u, v = 2 * math.pi * i / nu, 2 * math.pi * j / nv
            a = 3 + math.cos(u / 2) * math.sin(v) - math.sin(u / 2) * math.sin(2 * v)
            kv.append((round(a * math.cos(u), 9), round(a * math.sin(u), 9),
                       round(math.sin(u / 2) * math.sin(v) + math.cos(u / 2) * math.sin(2 * v), 9)))
    for i in range(nu):
        for j in range(nv):
            i2, j2, flip = (i + 1) % nu, (j + 1) % nv, i + 1 == nu
            a, b = i * nv + j, i * nv + j2
            c, d = i2 * nv + ((nv - j) % nv if flip else j), i2 * nv + ((nv - j2) % nv if flip else j2)
            kt += [(a, c, d), (a, d, b)]
    add("geo_klein_bottle.obj", "obj", "a Klein bottle (figure-eight immersion): closed, non-orientable, "
        "meeting itself along a circle", DECOMPOSE, len(kt), "-", obj_v(kv) + obj_f(kt))


# ---- OFF ------------------------------------------------------------------------

def make_off():
    cube = off_text(CUBE_V, CUBE_QUADS)
    add("off_counts_claim_more_vertices.off", "off", "header says 80 vertices, 8 follow", REJECT, None,
        "assimp/assimp#6668", cube.replace("8 6 0", "80 6 0", 1))
    add("off_counts_claim_fewer_faces.off", "off", "header says 3 faces, 6 follow", REJECT, None, "-",
        cube.replace("8 6 0", "8 3 0", 1))
    add("off_count_2pow32.off", "off", "vertex count 4294967296", REJECT, None, "assimp/assimp#6668",
        cube.replace("8 6 0", "4294967296 6 0", 1))
    add("off_count_20_digits.off", "off", "vertex count with 20 digits", REJECT, None, "-",
        cube.replace("8 6 0", "99999999999999999999 6 0", 1))
    add("off_count_negative.off", "off", "vertex count -8", REJECT, None, "-", cube.replace("8 6 0", "-8 6 0", 1))
    add("off_count_float.off", "off", "vertex count 8.0", REJECT, None, "-", cube.replace("8 6 0", "8.0 6 0", 1))
    add("off_face_index_out_of_range.off", "off", "face uses vertex 8 of 0..7", REJECT, None, "-",
        cube.replace("4 0 3 2 1", "4 0 3 2 8", 1))
    add("off_face_index_negative.off", "off", "face uses vertex -1", REJECT, None, "-",
        cube.replace("4 0 3 2 1", "4 0 3 2 -1", 1))
    add("off_face_count_huge.off", "off", "a face claims 1000000 vertices", REJECT, None, "-",
        cube.replace("4 0 3 2 1", "1000000 0 3 2 1", 1))
    add("off_face_claims_60000_corners.off", "off", "a face claims 60000 corners (under the limit) and lists 4",
        REJECT, None, "-", cube.replace("4 0 3 2 1", "60000 0 3 2 1", 1))
    add("off_face_count_zero.off", "off", "a face of 0 vertices", REJECT, None, "assimp/assimp#2864",
        cube.replace("4 0 3 2 1", "0", 1) + "# padding for the byte check\n")
    add("off_face_lists_too_few.off", "off", "a face says 4 and lists 3", REJECT, None, "-",
        cube.replace("4 0 3 2 1", "4 0 3 2", 1))
    add("off_coordinate_nan.off", "off", "coordinate nan", REJECT, None, "-", cube.replace("1 1 0", "1 nan 0", 1))
    add("off_4d.off", "off", "4OFF: four coordinates", REJECT, None, "-",
        "4OFF\n3 1 0\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n")
    add("off_binary.off", "off", "OFF BINARY", REJECT, None, "-", "OFF BINARY\n" + "\0" * 64)
    add("off_empty.off", "off", "empty file", REJECT, None, "-", "")
    add("off_ends_before_faces.off", "off", "the faces are missing", REJECT, None, "-",
        "OFF\n8 6 0\n" + "".join("%s %s %s\n" % v for v in CUBE_V) + "#" * 64 + "\n")
    add("off_no_keyword.off", "off", "counts on the first line, no OFF keyword", FIXUP, 12, "-",
        cube.replace("OFF\n", "", 1))
    add("off_counts_on_keyword_line.off", "off", "OFF 8 6 0 on one line", FIXUP, 12, "MeshInspector/MeshLib#3552",
        cube.replace("OFF\n8 6 0\n", "OFF 8 6 0\n", 1))
    add("off_comments_everywhere.off", "off", "comments before, between and after records", FIXUP, 12, "-",
        "# head\n" + cube.replace("\n", " # c\n\n"))
    add("off_cnoff_without_colours.off", "off", "CNOFF keyword but plain x y z records", FIXUP, 12,
        "CGAL/cgal#4501", cube.replace("OFF", "CNOFF", 1))
    add("off_coff_face_colours.off", "off", "COFF with vertex rgba and face colours of 3 and 4 values",
        FIXUP, 12, "-", "COFF\n8 6 0\n" + "".join("%s %s %s 1 0 0 1\n" % v for v in CUBE_V) +
        "".join("4 %s %s\n" % (" ".join(map(str, q)), "255 0 0" if i % 2 else "0.5 0.5 0.5 1")
                for i, q in enumerate(CUBE_QUADS)))
    add("off_crlf_bom.off", "off", "UTF-8 BOM and CRLF", FIXUP, 12, "-", b"\xef\xbb\xbf" + cube.replace("\n", "\r\n").encode())


# ---- PLY ascii ------------------------------------------------------------------

def make_ply_ascii():
    good = ply_ascii()
    add("plya_count_claims_more.ply", "ply-ascii", "face count 13, 12 follow", REJECT, None, "-",
        good.replace(b"element face 12", b"element face 13"))
    add("plya_data_after_last_element.ply", "ply-ascii", "a 13th face after the 12 declared", REJECT, None, "-",
        good + b"3 0 1 2\n")
    add("plya_index_out_of_range.ply", "ply-ascii", "face uses vertex 8 of 0..7", REJECT, None, "-",
        ply_ascii(faces=CUBE_TRIS[:-1] + [(0, 1, 8)]))
    add("plya_index_negative.ply", "ply-ascii", "face uses vertex -1", REJECT, None, "-",
        ply_ascii(faces=CUBE_TRIS[:-1] + [(0, 1, -1)]))
    add("plya_list_count_negative.ply", "ply-ascii", "list count -3 in a char count", REJECT, None,
        "dranjan/python-plyfile#89",
        good.replace(b"property list uchar int", b"property list char int").replace(b"\n3 0 3 2\n", b"\n-3 0 3 2\n", 1))
    add("plya_list_count_out_of_type.ply", "ply-ascii", "uchar list count 300", REJECT, None, "-",
        good.replace(b"\n3 0 3 2\n", b"\n300 0 3 2\n", 1))
    add("plya_face_claims_60000_corners.ply", "ply-ascii", "a ushort list count 60000 (under the limit) with 3 indices",
        REJECT, None, "-", good.replace(b"property list uchar int", b"property list ushort int")
        .replace(b"\n3 0 3 2\n", b"\n60000 0 3 2\n", 1))
    add("plya_coordinate_nan.ply", "ply-ascii", "coordinate nan", REJECT, None, "-",
        good.replace(b"\n1 1 0\n", b"\n1 nan 0\n", 1))
    add("plya_no_end_header.ply", "ply-ascii", "the header never ends", REJECT, None, "-",
        b"ply\nformat ascii 1.0\n" + "\n".join(PLY_VERT).encode() + b"\n")
    add("plya_no_format_line.ply", "ply-ascii", "no format line", REJECT, None, "-",
        good.replace(b"format ascii 1.0\n", b""))
    add("plya_unknown_property_type.ply", "ply-ascii", "property type int64", REJECT, None, "-",
        good.replace(b"property float x", b"property int64 x"))
    add("plya_float_list_count.ply", "ply-ascii", "list count type float", REJECT, None, "-",
        good.replace(b"property list uchar int", b"property list float int"))
    add("plya_element_count_2pow64.ply", "ply-ascii", "element count 18446744073709551616", REJECT, None, "-",
        good.replace(b"element face 12", b"element face 18446744073709551616"))
    add("plya_no_faces.ply", "ply-ascii", "vertices only", REJECT, None, "MeshInspector/MeshLib#5297",
        ply_head("ascii", PLY_VERT) + b"".join(b"%d %d %d\n" % v for v in CUBE_V))
    add("plya_extra_elements_and_lists.ply", "ply-ascii", "elements with lists before and after the mesh",
        FIXUP, 12, "-",
        ply_head("ascii", ["element material 2", "property list uchar float c", "property uchar id"] +
                 PLY_VERT + ["property float confidence"] + [PLY_FACE[0], PLY_FACE[1], "property list uint int junk"] +
                 ["element edge 1", "property int a", "property int b"]) +
        b"3 1 2 3 7\n0 0\n" + b"".join(b"%d %d %d nan\n" % v for v in CUBE_V) +
        b"".join(b"3 %d %d %d 2 5 6\n" % t for t in CUBE_TRIS) + b"0 1\n")
    add("plya_vertex_index_name.ply", "ply-ascii", "faces under the name vertex_index", FIXUP, 12,
        "PointCloudLibrary/pcl#579", good.replace(b"vertex_indices", b"vertex_index"))
    add("plya_quads.ply", "ply-ascii", "quads to fan-triangulate", FIXUP, 12, "-", ply_ascii(faces=CUBE_QUADS))
    add("plya_faces_before_vertices.ply", "ply-ascii", "the face element comes first", FIXUP, 12, "-",
        ply_head("ascii", PLY_FACE + PLY_VERT) + b"".join(b"3 %d %d %d\n" % t for t in CUBE_TRIS) +
        b"".join(b"%d %d %d\n" % v for v in CUBE_V))
    add("plya_integer_coordinates.ply", "ply-ascii", "x y z of types char, ushort, int", FIXUP, 12, "-",
        good.replace(b"property float x\nproperty float y\nproperty float z",
                     b"property char x\nproperty ushort y\nproperty int z"))
    add("plya_records_across_lines.ply", "ply-ascii", "records wrapped over several lines", FIXUP, 12, "-",
        ply_head("ascii", PLY_VERT + PLY_FACE) + b" ".join(b"%d %d %d" % v for v in CUBE_V) + b"\n" +
        b"\n".join(b"3\n%d %d\n%d" % t for t in CUBE_TRIS) + b"\n")


# ---- PLY binary -----------------------------------------------------------------

def make_ply_binary():
    for e, fmt in (("le", "ply-binary-le"), ("be", "ply-binary-be")):
        E = "<" if e == "le" else ">"
        good = ply_bin(e)
        hdr_len = good.index(b"end_header\n") + len(b"end_header\n")
        add("plyb_%s_cube.ply" % e, fmt, "a plain cube", FIXUP, 12, "-", good)
        add("plyb_%s_truncated_in_vertices.ply" % e, fmt, "the data stops inside the vertices", REJECT, None,
            "assimp/assimp#6784", good[:hdr_len + 50])
        add("plyb_%s_truncated_in_last_face.ply" % e, fmt, "the last face stops after 2 of its 4 indices",
            REJECT, None, "google/draco#1205",
            ply_bin(e, tris=CUBE_QUADS, ffmt="B4i", fhead=["element face 6", PLY_FACE[1]])[:-8])
        add("plyb_%s_vertex_count_2pow32_minus_1.ply" % e, fmt, "vertex count 4294967295", REJECT, None, "-",
            good.replace(b"element vertex 8", b"element vertex 4294967295"))
        add("plyb_%s_face_count_lies.ply" % e, fmt, "face count 1000 with 12 faces of data", REJECT, None, "-",
            good.replace(b"element face 12", b"element face 1000"))
        bad = bytearray(good)
        struct.pack_into(E + "i", bad, hdr_len + 96 + 13 * 5 + 1 + 4, 8)
        add("plyb_%s_index_out_of_range.ply" % e, fmt, "face 5 uses vertex 8 of 0..7", REJECT, None, "-", bytes(bad))
        struct.pack_into(E + "i", bad, hdr_len + 96 + 13 * 5 + 1 + 4, -2147483648)
        add("plyb_%s_index_int_min.ply" % e, fmt, "face 5 uses vertex -2147483648", REJECT, None, "-", bytes(bad))
        nanb = bytearray(good)
        struct.pack_into(E + "f", nanb, hdr_len + 12 * 3 + 4, float("nan"))
        add("plyb_%s_coordinate_nan.ply" % e, fmt, "a NaN coordinate", REJECT, None, "-", bytes(nanb))
        struct.pack_into(E + "f", nanb, hdr_len + 12 * 3 + 4, float("-inf"))
        add("plyb_%s_coordinate_inf.ply" % e, fmt, "an infinite coordinate", REJECT, None, "-", bytes(nanb))
        add("plyb_%s_trailing_garbage.ply" % e, fmt, "64 bytes of junk after the faces", REJECT, None, "-",
            good + bytes(range(64)))
        add("plyb_%s_trailing_newline.ply" % e, fmt, "a newline after the binary data", FIXUP, 12, "-", good + b"\n")
        neg = ply_bin(e, fhead=["element face 12", "property list char int vertex_indices"], ffmt="b3i")
        negb = bytearray(neg)
        negb[neg.index(b"end_header\n") + 11 + 96] = 0xFD  # first count -3
        add("plyb_%s_list_count_negative.ply" % e, fmt, "list count -3 in a char count", REJECT, None,
            "dranjan/python-plyfile#89", bytes(negb))
        add("plyb_%s_list_count_uint_max.ply" % e, fmt, "face list count 4294967295", REJECT, None,
            "google/draco#1205",
            ply_head("binary_little_endian" if e == "le" else "binary_big_endian",
                     PLY_VERT + ["element face 1", "property list uint int vertex_indices"]) +
            b"".join(struct.pack(E + "3f", *v) for v in CUBE_V) + struct.pack(E + "I3i", 0xFFFFFFFF, 0, 1, 2))
        add("plyb_%s_other_element_huge_list.ply" % e, fmt, "a skipped element's list claims 4 G doubles",
            REJECT, None, "google/draco#1205",
            ply_head("binary_little_endian" if e == "le" else "binary_big_endian",
                     ["element blob 1", "property list uint double data"] + PLY_VERT + PLY_FACE) +
            struct.pack(E + "I", 0xFFFFFFFF) + good[hdr_len:])
        add("plyb_%s_face_two_vertices.ply" % e, fmt, "a face with 2 vertices", REJECT, None, "assimp/assimp#2864",
            ply_head("binary_little_endian" if e == "le" else "binary_big_endian",
                     PLY_VERT + ["element face 1", "property list uchar int vertex_indices"]) +
            b"".join(struct.pack(E + "3f", *v) for v in CUBE_V) + struct.pack(E + "B2i", 2, 0, 1) + b"\0" * 4)
        add("plyb_%s_odd_types.ply" % e, fmt, "x double, y uchar, z short, ushort counts, uint indices, extra props",
            FIXUP, 12, "-",
            ply_head("binary_little_endian" if e == "le" else "binary_big_endian",
                     ["element vertex 8", "property double x", "property uchar y", "property short z",
                      "property float nx", "element face 12", "property uchar flags",
                      "property list ushort uint vertex_indices", "property list uchar float uv"]) +
            b"".join(struct.pack(E + "dBhf", *v, 0.5) for v in CUBE_V) +
            b"".join(struct.pack(E + "BH3IB2f", 7, 3, *t, 2, 0.25, 0.75) for t in CUBE_TRIS))
        add("plyb_%s_empty_element_huge_count.ply" % e, fmt, "an element of 10^12 records without properties",
            FIXUP, 12, "-",
            good.replace(b"end_header\n", b"element nothing 1000000000000\nend_header\n"))
    head, body = ply_bin("le").split(b"end_header\n", 1)
    add("plyb_le_header_crlf.ply", "ply-binary-le", "header lines end in CRLF", FIXUP, 12, "-",
        head.replace(b"\n", b"\r\n") + b"end_header\r\n" + body)
    add("plyb_le_header_only.ply", "ply-binary-le", "end_header and then nothing", REJECT, None, "-",
        ply_head("binary_little_endian", PLY_VERT + PLY_FACE))
    add("plyb_le_no_newline_after_end_header.ply", "ply-binary-le", "the file stops at 'end_header'", REJECT,
        None, "-", ply_head("binary_little_endian", PLY_VERT + PLY_FACE)[:-1])
    add("plyb_le_version_2.ply", "ply-binary-le", "format version 2.0", REJECT, None, "-",
        ply_bin("le").replace(b" 1.0\n", b" 2.0\n", 1))
    add("plyb_le_random_after_magic.ply", "ply-binary-le", "'ply' then random bytes", REJECT, None, "-",
        b"ply\n" + rand_bytes(3, 4096))


# ---- STL binary -----------------------------------------------------------------

def make_stl_binary():
    add("stlb_count_claims_more.stl", "stl-binary", "count 13 with 12 triangles of data", REJECT, None, "-",
        stl_bin(count=13))
    add("stlb_count_claims_fewer.stl", "stl-binary", "count 11 with 12 triangles of data", REJECT, None, "-",
        stl_bin(count=11))
    add("stlb_count_zero_with_data.stl", "stl-binary", "count 0 followed by 12 triangles", REJECT, None, "-",
        stl_bin(count=0))
    add("stlb_count_2pow31.stl", "stl-binary", "count 2147483648 (100 GB claimed)", REJECT, None,
        "area515/Photonic3D#108", stl_bin(count=1 << 31))
    add("stlb_truncated_in_triangle.stl", "stl-binary", "the file stops inside triangle 7", REJECT, None, "-",
        stl_bin(cut=84 + 50 * 7 + 20))
    add("stlb_header_solid_with_newline.stl", "stl-binary",
        "header 'solid name' padded with spaces and a newline: text-like, size decides", FIXUP, 12,
        "nschloe/meshio#530", stl_bin(header=b"solid exported\n".ljust(80, b" ")))
    add("stlb_header_solid_nul.stl", "stl-binary", "header 'solid' then NULs", FIXUP, 12, "sreiter/stl_reader#3",
        stl_bin(header=b"solid"))
    add("stlb_coordinate_nan.stl", "stl-binary", "a NaN vertex coordinate", REJECT, None, "-",
        stl_bin(override=(4, 5, float("nan"))))
    add("stlb_coordinate_inf.stl", "stl-binary", "an infinite vertex coordinate", REJECT, None, "-",
        stl_bin(override=(0, 0, float("inf"))))
    add("stlb_nan_normals.stl", "stl-binary", "NaN normals, which are not read", FIXUP, 12, "-",
        stl_bin(override=(2, -1, float("nan"))))
    add("stlb_near_float_max.stl", "stl-binary", "coordinates at +-3.4e38", DECOMPOSE, 12, "-",
        stl_bin(pts=[tuple((2 * c - 1) * 3.4e38 for c in v) for v in CUBE_V]))
    add("stlb_50_bytes.stl", "stl-binary", "50 bytes: shorter than the header", REJECT, None, "-", b"\1" * 50)
    add("stlb_zero_triangles.stl", "stl-binary", "a valid empty file", REJECT, None, "-", stl_bin(tris=[]))
    add("stlb_degenerate_facets.stl", "stl-binary", "facets with repeated corners", FIXUP, 14, "-",
        stl_bin(tris=CUBE_TRIS + [(0, 0, 1), (2, 2, 2)]))
    add("stlb_1000_copies.stl", "stl-binary", "one facet 1000 times", DECOMPOSE, 1000, "-",
        stl_bin(tris=[CUBE_TRIS[0]] * 1000))


# ---- STL ascii ------------------------------------------------------------------

def make_stl_ascii():
    good = stl_ascii()
    add("stla_cube.stl", "stl-ascii", "a plain cube", FIXUP, 12, "-", good)
    add("stla_missing_endsolid.stl", "stl-ascii", "no endsolid after whole facets (issue 18: read, warned)", FIXUP, 12, "-",
        good[:good.rindex("endsolid")])
    add("stla_missing_endloop.stl", "stl-ascii", "a facet without endloop", REJECT, None, "-",
        good.replace("    endloop\n", "", 1))
    add("stla_two_vertices.stl", "stl-ascii", "a facet of two vertices", REJECT, None, "-",
        stl_ascii(facet_hook=lambda i, b: b[:2] + b[3:] if i == 3 else b))
    add("stla_coordinate_nan.stl", "stl-ascii", "a NaN vertex coordinate", REJECT, None, "-",
        good.replace("vertex 1.0 1.0 0.0", "vertex 1.0 NaN 0.0", 1))
    add("stla_coordinate_1e400.stl", "stl-ascii", "1e400 overflows a double", REJECT, None, "-",
        good.replace("vertex 1.0 1.0 0.0", "vertex 1.0 1e400 0.0", 1))
    add("stla_hex_coordinate.stl", "stl-ascii", "a hex float coordinate", REJECT, None, "-",
        good.replace("vertex 1.0 1.0 0.0", "vertex 0x1p0 1.0 0.0", 1))
    add("stla_garbage_after_endsolid.stl", "stl-ascii", "text after endsolid", REJECT, None, "-", good + "facet\n")
    add("stla_solid_only.stl", "stl-ascii", "just 'solid'", REJECT, None, "-", "solid\n")
    add("stla_nan_normals.stl", "stl-ascii", "facet normal nan nan nan, which is not read", FIXUP, 12, "-",
        good.replace("facet normal 0 0 0", "facet normal nan nan nan"))
    add("stla_uppercase_keywords.stl", "stl-ascii", "SOLID FACET NORMAL ... in capitals", FIXUP, 12, "-",
        good.upper())
    add("stla_no_normal.stl", "stl-ascii", "facets without 'normal'", FIXUP, 12, "-",
        good.replace("facet normal 0 0 0", "facet"))
    add("stla_quad_facet.stl", "stl-ascii", "a facet loop of 4 vertices (issue 18: a facet is a triangle)", REJECT, None, "-",
        "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nendsolid q\n")
    add("stla_two_solids.stl", "stl-ascii", "two solids in one file", FIXUP, 12, "-",
        stl_ascii(CUBE_TRIS[:5], name="a") + stl_ascii(CUBE_TRIS[5:], name="b"))
    add("stla_crlf_tabs.stl", "stl-ascii", "CRLF line ends and tabs", FIXUP, 12, "-",
        good.replace("\n", "\r\n").replace("  ", "\t"))
    add("stla_exponents.stl", "stl-ascii", "coordinates written 1.000000e+00", FIXUP, 12, "-",
        stl_ascii(vertex_fmt="%e %e %e"))
    add("stla_keyword_garbage.stl", "stl-ascii", "'vertexx' instead of 'vertex'", REJECT, None, "-",
        good.replace("vertex", "vertexx", 1))


# ---- .seg -------------------------------------------------------------------------

def make_seg():
    add("seg_negative_label.seg", "seg", "label -1", REJECT, None, "-", "0\n1\n-1\n")
    add("seg_fractional_label.seg", "seg", "label 2.0", REJECT, None, "-", "0\n2.0\n")
    add("seg_label_2pow32_minus_1.seg", "seg", "label 4294967295 (reserved for 'none')", REJECT, None, "-",
        "0\n4294967295\n")
    add("seg_label_20_digits.seg", "seg", "label with 20 digits", REJECT, None, "-", "0\n" + "9" * 20 + "\n")
    add("seg_text.seg", "seg", "a word among the labels", REJECT, None, "-", "0\n1\nhead\n")
    add("seg_random_bytes.seg", "seg", "random bytes", REJECT, None, "-",
        rand_bytes(9, 2048))
    add("seg_line_over_1mib.seg", "seg", "1.5 MiB of blanks on one line", REJECT, None, "-",
        "0 " + " " * (3 << 19) + "1\n")
    add("seg_crlf.seg", "seg", "CRLF line ends", FIXUP, 5, "-", "0\r\n0\r\n1\r\n2\r\n2\r\n")
    add("seg_one_line.seg", "seg", "labels separated by spaces, not lines", FIXUP, 6, "-", "0 0 1 1 2 3")
    add("seg_bom.seg", "seg", "UTF-8 BOM", FIXUP, 3, "-", b"\xef\xbb\xbf5\n6\n7\n")
    add("seg_empty.seg", "seg", "no labels at all", FIXUP, 0, "-", "")


def main():
    make_obj()
    make_off()
    make_ply_ascii()
    make_ply_binary()
    make_stl_binary()
    make_stl_ascii()
    make_seg()
    names = set()
    for e in entries:
        assert e[0] not in names, e[0]
        names.add(e[0])
    keep = {"MANIFEST.tsv", "make_hostile.py", "run_hostile.cmake"}
    for f in os.listdir(HERE):
        if f not in keep and f not in names and os.path.isfile(os.path.join(HERE, f)):
            os.remove(os.path.join(HERE, f))
    for name, fmt, what, expected, faces, ref, data in entries:
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(data)
    with open(os.path.join(HERE, "MANIFEST.tsv"), "w", newline="\n") as f:
        f.write("file\tformat\twhat_is_wrong\texpected\tinput_faces\tref\n")
        for name, fmt, what, expected, faces, ref, data in entries:
            f.write("\t".join((name, fmt, what, expected, faces, ref)) + "\n")
    print("%d files" % len(entries))


if __name__ == "__main__":
    main()
