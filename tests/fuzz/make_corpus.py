#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets: tests/fuzz/corpus/<target>/.

Reader targets get real files: the hand-written good and bad files of
tests/data/io, the small files of tests/hostile, and meshes made here (a
tetrahedron, a cube of quads, a labelled cube, a tube) in every format and
encoding. With --mkshape PATH (the built examples/mkshape), synthetic
shapes of about 100 triangles are added too; without it, shape files
already in the corpus stay as they are.

The other targets decode their bytes as fuzz_<target>.c describes; their
seeds are written in that layout, one per mode worth reaching (every shape,
tubes, soups, parameter sets, cancellation, allocation failure, sinks that
refuse). Keep this file in step with the decoders.

Deterministic: run it again and git shows no change.
Usage: python3 tests/fuzz/make_corpus.py [--mkshape build/examples/mkshape]
"""
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TESTS = os.path.dirname(HERE)
CORPUS = os.path.join(HERE, "corpus")
SMALL = 8192  # bytes: larger files teach a fuzzer little and slow it down

TETRA_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]
CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_Q = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
CUBE_T = [t for q in CUBE_Q for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]


def tube(rings=6, seg=8):
    v, f = [], []
    for r in range(rings):
        rad = 0.5 + 0.4 * math.sin(r)
        for s in range(seg):
            a = 2 * math.pi * s / seg
            v.append((r * 0.5, rad * math.cos(a), rad * math.sin(a)))
    v += [(-0.3, 0, 0), ((rings - 1) * 0.5 + 0.3, 0, 0)]
    for r in range(rings - 1):
        for s in range(seg):
            a, c = r * seg + s, r * seg + (s + 1) % seg
            f += [(a, c, c + seg), (a, c + seg, a + seg)]
    for s in range(seg):
        f.append((rings * seg, (s + 1) % seg, s))
        f.append((rings * seg + 1, (rings - 1) * seg + s, (rings - 1) * seg + (s + 1) % seg))
    return v, f


def num(x):
    return repr(float(x)) if x != int(x) else str(int(x))


def obj(v, f, labels=None):
    out = ["# seed"] + ["v %s %s %s" % tuple(num(c) for c in p) for p in v]
    if labels is None:
        out += ["f " + " ".join(str(i + 1) for i in face) for face in f]
    else:
        for lab in sorted(set(labels)):
            out.append("g component_%d" % lab)
            out += ["f " + " ".join(str(i + 1) for i in face) for face, l in zip(f, labels) if l == lab]
    return ("\n".join(out) + "\n").encode()


def off(v, f, colours=False):
    out = ["OFF", "%d %d 0" % (len(v), len(f))] + [" ".join(num(c) for c in p) for p in v]
    for i, face in enumerate(f):
        s = "%d %s" % (len(face), " ".join(map(str, face)))
        out.append(s + (" %d %d %d" % (i * 40 % 256, 128, 255 - i * 20 % 256) if colours else ""))
    return ("\n".join(out) + "\n").encode()


def ply(v, f, enc, labels=None):
    head = ["ply", "format %s 1.0" % enc, "element vertex %d" % len(v), "property float x",
            "property float y", "property double z", "element face %d" % len(f),
            "property list uchar int vertex_indices"]
    if labels is not None:
        head.append("property uint label")
    head.append("end_header")
    b = ("\n".join(head) + "\n").encode()
    if enc == "ascii":
        b += "".join("%s %s %s\n" % tuple(num(c) for c in p) for p in v).encode()
        for i, face in enumerate(f):
            s = "%d %s" % (len(face), " ".join(map(str, face)))
            b += (s + (" %d" % labels[i] if labels is not None else "") + "\n").encode()
        return b
    e = "<" if enc == "binary_little_endian" else ">"
    for p in v:
        b += struct.pack(e + "ffd", *p)
    for i, face in enumerate(f):
        b += struct.pack(e + "B%di" % len(face), len(face), *face)
        if labels is not None:
            b += struct.pack(e + "I", labels[i])
    return b


def tris(f):
    return [t for face in f for t in ((face[0], face[k], face[k + 1]) for k in range(1, len(face) - 1))]


def stl_ascii(v, f):
    out = ["solid seed"]
    for t in tris(f):
        out += ["facet normal 0 0 0", "outer loop"] + ["vertex %s %s %s" % tuple(num(c) for c in v[i]) for i in t]
        out += ["endloop", "endfacet"]
    return ("\n".join(out + ["endsolid seed"]) + "\n").encode()


def stl_binary(v, f, header=b"binary seed"):
    t = tris(f)
    b = header.ljust(80, b" ") + struct.pack("<I", len(t))
    for face in t:
        b += struct.pack("<3f", 0, 0, 0)
        for i in face:
            b += struct.pack("<3f", *v[i])
        b += b"\0\0"
    return b


class Writer:
    def __init__(self):
        self.wanted = {}

    def put(self, target, name, data):
        self.wanted.setdefault(target, {})[name] = data

    def copy_dir(self, target, src, exts, prefix):
        if not os.path.isdir(src):
            return
        for n in sorted(os.listdir(src)):
            p = os.path.join(src, n)
            if os.path.isfile(p) and os.path.splitext(n)[1].lower() in exts and os.path.getsize(p) <= SMALL:
                with open(p, "rb") as fh:
                    self.put(target, prefix + n, fh.read())

    def flush(self, keep_prefixes):
        for target, files in sorted(self.wanted.items()):
            d = os.path.join(CORPUS, target)
            os.makedirs(d, exist_ok=True)
            for n in sorted(os.listdir(d)):
                if n not in files and not n.startswith(keep_prefixes):
                    os.remove(os.path.join(d, n))
            for n, data in sorted(files.items()):
                p = os.path.join(d, n)
                if not os.path.exists(p) or open(p, "rb").read() != data:
                    with open(p, "wb") as fh:
                        fh.write(data)


def reader_seeds(w, mkshape):
    io = os.path.join(TESTS, "data", "io")
    hostile = os.path.join(TESTS, "hostile")
    ext = {"read_obj": {".obj"}, "read_off": {".off", ".coff"}, "read_ply": {".ply"},
           "read_stl": {".stl"}, "read_seg": {".seg"}}
    for t, e in ext.items():
        for sub in ("good", "bad"):
            w.copy_dir(t, os.path.join(io, sub), e, "io_%s_" % sub)
        w.copy_dir(t, hostile, e, "hostile_")
    w.copy_dir("read_stl", os.path.join(io, "bad"), {".bin"}, "io_bad_")
    lab = [i // 2 for i in range(12)]
    tv, tf = tube()
    meshes = {"tetra": (TETRA_V, TETRA_F), "cube_quads": (CUBE_V, CUBE_Q), "tube": (tv, tf)}
    for n, (v, f) in meshes.items():
        w.put("read_obj", "gen_%s.obj" % n, obj(v, f))
        w.put("read_off", "gen_%s.off" % n, off(v, f))
        w.put("read_stl", "gen_%s_ascii.stl" % n, stl_ascii(v, f))
        w.put("read_stl", "gen_%s_binary.stl" % n, stl_binary(v, f))
        for enc in ("ascii", "binary_little_endian", "binary_big_endian"):
            w.put("read_ply", "gen_%s_%s.ply" % (n, enc), ply(v, f, enc))
    w.put("read_obj", "gen_cube_groups.obj", obj(CUBE_V, CUBE_T, lab))
    w.put("read_off", "gen_cube_colours.off", off(CUBE_V, CUBE_T, True))
    w.put("read_stl", "gen_cube_binary_solid_header.stl", stl_binary(CUBE_V, CUBE_T, b"solid but binary"))
    for enc in ("ascii", "binary_little_endian", "binary_big_endian"):
        w.put("read_ply", "gen_cube_labels_%s.ply" % enc, ply(CUBE_V, CUBE_T, enc, lab))
    # what other tools write (issue 18): classic Mac line ends, OBJ
    # continuations, OFF as one stream of values, ASCII STL without endsolid
    w.put("read_obj", "gen_tube_cr.obj", obj(tv, tf).replace(b"\n", b"\r"))
    w.put("read_obj", "gen_cube_quads_continued.obj", obj(CUBE_V, CUBE_Q).replace(b"f 1 ", b"f 1 \\\n "))
    w.put("read_off", "gen_tetra_cr.off", off(TETRA_V, TETRA_F).replace(b"\n", b"\r"))
    w.put("read_off", "gen_cube_quads_one_line.off", off(CUBE_V, CUBE_Q).replace(b"\n", b" ").strip())
    w.put("read_stl", "gen_tetra_ascii_cr.stl", stl_ascii(TETRA_V, TETRA_F).replace(b"\n", b"\r"))
    w.put("read_stl", "gen_tetra_ascii_no_endsolid.stl",
          stl_ascii(TETRA_V, TETRA_F)[:stl_ascii(TETRA_V, TETRA_F).rindex(b"endsolid")])
    w.put("read_seg", "gen_twelve.seg", "".join("%d\n" % l for l in lab).encode())
    w.put("read_seg", "gen_crlf_bom.seg", b"\xef\xbb\xbf0\r\n1\r\n4294967294\r\n")
    w.put("read_seg", "gen_one_line.seg", b"0 1 2 3\t4 5")
    w.put("read_seg", "gen_empty.seg", b"")
    # the sniffing path: one of each kind
    for t, n in (("read_obj", "gen_cube_groups.obj"), ("read_off", "gen_cube_colours.off"),
                 ("read_ply", "gen_cube_labels_ascii.ply"), ("read_ply", "gen_tube_binary_big_endian.ply"),
                 ("read_stl", "gen_tetra_ascii.stl"), ("read_stl", "gen_cube_binary_solid_header.stl"),
                 ("read_off", "gen_tetra.off")):
        w.put("read_auto", n, w.wanted[t][n])
    w.put("read_auto", "gen_off_without_keyword.off", off(TETRA_V, TETRA_F)[4:])
    w.put("read_auto", "gen_tube_cr.obj", w.wanted["read_obj"]["gen_tube_cr.obj"])
    w.put("read_auto", "gen_cube_quads_one_line.off", w.wanted["read_off"]["gen_cube_quads_one_line.off"])
    w.copy_dir("read_auto", hostile, {".obj", ".off", ".ply", ".stl"}, "hostile_")
    if mkshape:
        with tempfile.TemporaryDirectory() as tmp:
            for shape in ("capsule", "jack4", "torus"):
                for fmt, target in (("obj", "read_obj"), ("off", "read_off"), ("ply", "read_ply"),
                                    ("stl", "read_stl")):
                    out = os.path.join(tmp, "%s.%s" % (shape, fmt))
                    subprocess.run([mkshape, shape, "--faces", "100", "-o", out, "--seg",
                                    os.path.join(tmp, shape + ".seg")], check=True, stdout=subprocess.DEVNULL)
                    with open(out, "rb") as fh:
                        w.put(target, "shape_%s.%s" % (shape, fmt), fh.read())
                with open(os.path.join(tmp, shape + ".seg"), "rb") as fh:
                    w.put("read_seg", "shape_%s.seg" % shape, fh.read())
    else:
        # keep the shape files made before
        for t in ("read_obj", "read_off", "read_ply", "read_stl", "read_seg"):
            d = os.path.join(CORPUS, t)
            if os.path.isdir(d):
                for n in sorted(os.listdir(d)):
                    if n.startswith("shape_"):
                        with open(os.path.join(d, n), "rb") as fh:
                            w.put(t, n, fh.read())


# ---- the byte layouts of the other targets ------------------------------------

def u8(*xs):
    return bytes(x & 0xff for x in xs)


def u16(x):
    return struct.pack("<H", x & 0xffff)


def u32(x):
    return struct.pack("<I", x & 0xffffffff)


def soup_cube():
    """fz_soup_from_bytes: mode 0 (coordinates u8 % 8), nv 8, nf 12."""
    b = u8(0, 7) + u16(11)
    for p in CUBE_V:
        b += u8(*p)
    for t in CUBE_T:
        b += u8(*t)
    return b


SHAPES = ["capsule", "step", "neck", "bent", "y", "dumbbell", "jack", "jack1", "jack4", "table", "animal",
          "hand", "torus", "genus2"]
FAST = ["capsule", "step", "neck", "dumbbell", "torus"]


def mesh_create_seeds(w):
    def header(flags, pad, nv, nf, tol, limits, fail_at=None):
        h = u8(flags, pad) + u16(nv) + u16(nf) + u8(tol, limits)
        if fail_at is not None:
            h += u16(fail_at)
        return h.ljust(16, b"\0")

    def coords(pts, kind, stride):
        b = b""
        for p in pts:
            rec = struct.pack("<3f" if kind == "f" else "<3d", *p)
            b += rec.ljust(stride, b"\0")
        return b[: len(b) - (stride - len(rec))] if pts else b

    def idx(f):
        return b"".join(u16(i) for t in f for i in t)

    cube_d = coords(CUBE_V, "d", 24)
    w.put("mesh_create", "cube_double_cleanup", header(0x08, 0, 8, 12, 3, 0) + cube_d + idx(CUBE_T))
    w.put("mesh_create", "cube_double_no_cleanup", header(0x00, 0, 8, 12, 3, 0) + cube_d + idx(CUBE_T))
    w.put("mesh_create", "cube_float_stride16",
          header(0x09, 0x84, 8, 12, 3, 0) + coords(CUBE_V, "f", 16) + idx(CUBE_T))
    w.put("mesh_create", "cube_float_odd_stride13",
          header(0x09, 0x81, 8, 12, 0, 0) + coords(CUBE_V, "f", 13) + idx(CUBE_T))
    w.put("mesh_create", "stride_too_small", header(0x08, 0x40, 8, 12, 3, 0) + cube_d + idx(CUBE_T))
    w.put("mesh_create", "small_integer_coordinates",
          header(0x0a, 0, 16, 24, 3, 0) + bytes(i % 251 for i in range(16 * 24)) + idx(CUBE_T * 2))
    w.put("mesh_create", "index_out_of_range", header(0x0c, 0, 8, 12, 3, 0) + cube_d + idx(CUBE_T[:-1] + [(0, 1, 9)]))
    w.put("mesh_create", "max_vertices_7", header(0x08, 0, 8, 12, 3, 0x0f) + cube_d + idx(CUBE_T))
    w.put("mesh_create", "max_faces_11", header(0x08, 0, 8, 12, 3, 0x2e) + cube_d + idx(CUBE_T))
    w.put("mesh_create", "fail_allocation_5", header(0x38, 0, 8, 12, 3, 0, 5) + cube_d + idx(CUBE_T))
    nan = [(0, 0, 0), (1, 0, 0), (0, float("nan"), 0), (0, 0, 1)]
    w.put("mesh_create", "nan_coordinate", header(0x08, 0, 4, 4, 3, 0) + coords(nan, "d", 24) + idx(TETRA_F))
    huge = [(x * 1e30, y * 1e30, z * 1e30) for x, y, z in TETRA_V]
    w.put("mesh_create", "coordinates_1e30", header(0x08, 0, 4, 4, 3, 0) + coords(huge, "d", 24) + idx(TETRA_F))
    fmax = [(x * 3.4028234663852886e38, y * 3.4028234663852886e38, -z * 3.4028234663852886e38)
            for x, y, z in TETRA_V]
    w.put("mesh_create", "coordinates_flt_max_float",
          header(0x09, 0, 4, 4, 3, 0) + coords(fmax, "f", 12) + idx(TETRA_F))
    w.put("mesh_create", "coordinates_flt_max_double",
          header(0x08, 0, 4, 4, 3, 0) + coords(fmax, "d", 24) + idx(TETRA_F))
    for i, tol in ((0, "0"), (6, "0.5"), (10, "nan"), (8, "negative")):
        w.put("mesh_create", "weld_tolerance_" + tol, header(0x08, 0, 8, 12, i, 0) + cube_d + idx(CUBE_T))
    dup = [(0, 1, 2)] * 6 + [(2, 1, 0), (0, 0, 1)]
    w.put("mesh_create", "duplicates_and_degenerate", header(0x08, 0, 4, 8, 3, 0) +
          coords(TETRA_V, "d", 24) + idx(dup))
    w.put("mesh_create", "no_triangles", header(0x08, 0, 8, 0, 3, 0) + cube_d)


def decomp_params_bytes(last=5, advance=0, step=0, measure=0, smooth=1, width=2, turn=0, jump=0, noise=0,
                        split=0, area=0, bad=None):
    f = 1 | (2 if advance else 0) | (4 if measure else 0) | (8 if split else 0)
    extra = b""
    if bad is not None:
        f |= 0xe0
        extra = u8(*bad)
    return u8(f, last - 1, step, smooth, width, turn, jump, noise, area) + extra


def decompose_seeds(w):
    slow = {"jack", "jack1", "jack4", "table", "animal", "hand", "genus2"}  # made at 300 only
    for i, name in enumerate(SHAPES):
        for c, faces in ((0, 100), (1, 300), (3, 2000)):
            if name not in slow or faces == 300:
                w.put("decompose", "shape_%s_%d" % (name, faces), u8(0, 0, i, c, 0, 0))
    # edits: drop (0), repeat (1), flip (2), move (3), pinch (4), degenerate (5),
    # scale (6), far away (7), flatten (8), noise (9)
    edits = [(0, 5, 0), (1, 7, 0), (2, 9, 0), (3, 11, 3, [200, 10, 90]), (4, 13, 21, [1]), (5, 15, 0),
             (9, 0, 0, [1] * 600)]
    b = b""
    for e in edits:
        b += u8(e[0]) + u16(e[1]) + u16(e[2]) + (u8(*e[3]) if len(e) > 3 else b"")
    w.put("decompose", "shape_hand_300_scanner_edits", u8(0, 0, 11, 1, len(edits)) + b + u8(0))
    w.put("decompose", "shape_dumbbell_scaled_2pow20",
          u8(0, 0, 5, 1, 1) + u8(6 | 16) + u16(0) + u16(0) + u8(52) + u8(0))
    w.put("decompose", "shape_dumbbell_far_away", u8(0, 0, 5, 1, 1) + u8(7) + u16(0) + u16(0) + u8(30) + u8(0))
    w.put("decompose", "shape_torus_flattened", u8(0, 0, 12, 1, 1) + u8(8) + u16(0) + u16(0) + u8(2) + u8(0))
    # tubes: rings, segments, bend, open, radii
    profiles = {"bulge": [4, 8, 12, 16, 16, 12, 8, 4, 8, 16, 24, 16, 8],
                "pinched": [8, 8, 8, 0, 8, 8, 8],
                "steps": [20] * 8 + [6] * 8 + [14] * 8}
    for k, (n, r) in enumerate(sorted(profiles.items())):
        w.put("decompose", "tube_" + n, u8(2, 0, len(r) - 2, 10, 20 * k, 0) + u8(*r) + u8(0, 0))
    w.put("decompose", "tube_open", u8(2, 0, 8, 12, 30, 1) + u8(*([12] * 10)) + u8(0, 0))
    w.put("decompose", "soup_cube", u8(3, 0) + soup_cube() + u8(0))
    w.put("decompose", "soup_cube_no_cleanup_exact_weld", u8(3, 3) + soup_cube() + u8(0))
    # parameter sets on the capsule and the jack
    for name, idx in (("capsule", 0), ("jack4", 8)):
        base = u8(0, 0, idx, 1, 0)
        w.put("decompose", "params_%s_fixed_area_gaussian" % name,
              base + decomp_params_bytes(advance=1, step=3, measure=1, smooth=2, width=4))
        w.put("decompose", "params_%s_split_no_smoothing" % name,
              base + decomp_params_bytes(smooth=0, split=1, turn=4, jump=2, noise=3, area=4))
        for last in range(1, 5):
            w.put("decompose", "params_%s_last_stage_%d" % (name, last), base + decomp_params_bytes(last=last))
        w.put("decompose", "params_%s_invalid_width" % name, base + decomp_params_bytes(bad=(1, 3)))
    # progress: watched (4), cancelled at call 3 (8)
    w.put("decompose", "progress_watched", u8(0, 4, 8, 1, 0, 0))
    w.put("decompose", "progress_cancel_at_3", u8(0, 12, 8, 1, 0, 0, 3))
    w.put("decompose", "allocation_7_fails", u8(0, 0x30) + u16(7) + u8(8, 1, 0, 0))
    w.put("decompose", "determinism_twice", u8(0, 0x40, 10, 0, 0, 0))


# Triangles of the fast shapes at target_faces 100, as measured: seeds that
# give one byte per triangle put the bytes after them where the decoder
# expects them (a changed shape only shifts them).
FAST_100 = {"capsule": 104, "step": 104, "neck": 98, "dumbbell": 100, "torus": 88}


def write_seeds(w):
    precisions = [9, 17, 0, 1, 2, 5, 6, 8, 12, 15, 16, 18, -1, 100]
    for i, name in enumerate(FAST):
        n = FAST_100[name]
        # shape of 100, cleanup on, groups, every format; labels: four bands
        for p in (17, 9, 2):
            w.put("write", "shape_%s_bands_p%d" % (name, p),
                  u8(1, 0xff, 1, i, 0) + u8(*[4 * k // n for k in range(n)]) + u8(precisions.index(p)))
    n = FAST_100["torus"]
    w.put("write", "shape_capsule_no_labels_p9", u8(1, 0xfd, 0, 0, 0, 0))
    w.put("write", "shape_torus_any_labels_p5", u8(1, 0xff, 3, 4, 0) + bytes(k * 37 % 256 for k in range(4 * n)) + u8(5))
    w.put("write", "shape_torus_unlabelled_some_p16", u8(1, 0xff, 2, 4, 0) +
          b"".join(u8(0) if k % 7 == 0 else u8(1, k % 3) for k in range(n)) + u8(10))
    w.put("write", "shape_torus_sink_and_alloc_fail", u8(1, 0xff, 0xc1, 4, 0) + u8(*([1] * n)) + u8(0) +
          u8(*range(18)))
    w.put("write", "soup_cube", u8(0, 0xfc, 1) + soup_cube() + u8(*range(12)) + u8(1))
    w.put("write", "soup_cube_cleanup", u8(0, 0xfd, 1) + soup_cube() + u8(*range(12)) + u8(0))
    special = u8(2, 3) + u16(3) + b"".join(u8(8, 11) for _ in range(9)) + u8(0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2)
    w.put("write", "soup_near_dbl_max_p17", u8(0, 0xfc, 1) + special + u8(0, 1, 2, 3) + u8(1))
    w.put("write", "soup_near_dbl_max_p5", u8(0, 0xfc, 1) + special + u8(0, 1, 2, 3) + u8(5))


def metrics_seeds(w):
    for i, name in enumerate(FAST):
        n = FAST_100[name]
        # the shape's parts against a noisy copy (mode 12: parts, noise of
        # two labels); against one segment (mode 3)
        w.put("metrics", "shape_%s_parts_vs_noisy" % name, u8(1, 0, 2, 12) + u32(0x12345678) + u8(i, 0) +
              u8(200) * n + b"".join(u8(5, 1) if k % 9 == 0 else u8(200) for k in range(n)))
        w.put("metrics", "shape_%s_parts_vs_one" % name, u8(1, 0, 2, 3) + u32(7) + u8(i, 0) + u8(200) * n)
    n = FAST_100["torus"]
    w.put("metrics", "shape_capsule_identical", u8(1, 2, 2, 2) + u32(99) + u8(0, 0) + u8(200) * 2 * 104)
    w.put("metrics", "shape_torus_six_vs_any", u8(1, 0, 40, 1) + u32(1) + u8(4, 0) + bytes(k * 37 % 256 for k in range(5 * n)))
    w.put("metrics", "shape_neck_face_per_segment", u8(1, 0, 4, 2) + u32(5) + u8(2, 0) + u8(200) * 98)
    w.put("metrics", "shape_dumbbell_alloc_fail", u8(1, 4, 2, 3) + u32(3) + u8(3, 0) + u8(200) * 100 + u8(2))
    w.put("metrics", "soup_cube", u8(0, 0, 20, 0) + u32(0) + soup_cube() + bytes(range(12)))
    w.put("metrics", "soup_cube_cleanup", u8(0, 1, 20, 0) + u32(0) + soup_cube() + bytes(range(12)))


def pick(x, lo, hi):
    """pick_or: a value of [lo, hi] as a 16-bit fraction."""
    return u8(255) + u16(round((x - lo) / (hi - lo) * 65535))


def render_seeds(w):
    def params(width=32, height=24, shading=0, wire=0.75, az=30, el=20, up=1, fov=30, margin=0.04, zoom=1,
               views=1, ss=1):
        return (u8(width - 1, height - 1, shading) + pick(wire, 0, 4) + pick(az, -720, 720) + pick(el, -90, 90) +
                u8(up) + pick(fov, 1, 170) + pick(margin, 0, 0.45) + pick(zoom, 0.1, 8) + u8(views - 1, ss - 1))

    def png(in4=True, level=6, filt=0, channels=0):
        return u8(0 if in4 else 1, level, 1, filt + 1, {0: 0, 3: 1, 4: 2}[channels])

    none = u8(0, 0)  # no overlay lines
    cube = soup_cube()
    w.put("render", "cube_default", u8(0, 0, 0) + cube + params() + none + png())
    w.put("render", "cube_labels_outlines_wire",
          u8(0x80, 0x0d, 0) + cube + u8(*range(12)) + params(shading=1) + none + png(level=9, filt=-1))
    w.put("render", "cube_face_rgb_flat", u8(0x40, 0, 0) + cube + bytes(range(36)) + params(shading=2) + none +
          png(in4=False, level=0, filt=4, channels=3))
    w.put("render", "cube_views_supersampled", u8(0, 0x10, 0) + cube + params(views=4, ss=3, az=45, el=60) + none +
          png(level=1, filt=2))
    w.put("render", "cube_perspective_z_up", u8(0, 0x20, 0) + cube + params(up=2, fov=60, zoom=2) + none +
          png(level=3, filt=1, channels=4))
    lines = u8(4, 3) + b"".join(u8(200, v) for v in (0, 0, 0, 8, 8, 8, 0, 8, 0, 8, 0, 8)) + u8(0, 1, 1, 2, 2, 9)
    lines += u8(0, 1, 0) + pick(3, 0, 6) + pick(2, 0, 8) + u8(1) + pick(0.01, 0, 0.1) + pick(0.3, 0, 1)
    w.put("render", "cube_skeleton_lines_xray", u8(0, 0, 0x10) + cube + params() + lines + png())
    w.put("render", "cube_alloc_fail", u8(0, 0, 0x60) + cube + params() + none + u8(2) + png())
    w.put("render", "bad_index", u8(0, 0, 0) + u8(0x80, 3) + u16(1) + u8(0) * 12 + u8(0, 1, 2, 0, 1, 7) +
          params() + none + png())
    w.put("render", "special_coordinates", u8(0, 0, 0) + u8(2, 3) + u16(3) +
          b"".join(u8(0, k) for k in range(12)) + u8(0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2) + params() + none + png())
    w.put("render", "views_17_refused", u8(0, 0, 7) + cube + params() + u8(0) + none + png())


def main():
    mkshape = None
    if len(sys.argv) == 3 and sys.argv[1] == "--mkshape":
        mkshape = sys.argv[2]
    elif len(sys.argv) != 1:
        sys.exit(__doc__)
    w = Writer()
    reader_seeds(w, mkshape)
    mesh_create_seeds(w)
    decompose_seeds(w)
    write_seeds(w)
    metrics_seeds(w)
    render_seeds(w)
    # inputs a fuzzing campaign found worth keeping (min_<sha1>, merged in
    # by libFuzzer -merge=1; found_<what>, named by hand) stay
    w.flush(("min_", "found_"))


if __name__ == "__main__":
    main()
