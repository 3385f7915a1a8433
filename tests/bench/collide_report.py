#!/usr/bin/env python3
"""Tables and the SVG chart of docs/collision.md from collidebench logs.

usage: collide_report.py RUNS_DIR OUT.svg

RUNS_DIR holds the logs tests/bench/collide_runs.sh writes:
first_<density>_<bv>_<top>_<rep>.log, all_..., build_<bv>_<top>.log,
ant_first_..., ant_all_..., ant_build_.... Each figure is the median over
the repetitions. Prints markdown tables on stdout.
"""
import glob
import os
import re
import statistics
import sys

DENS = ["sparse", "normal", "dense"]
# the figures the issue gives for the same scenarios on this kind of machine
RAPID_FIRST = {"sparse": 0.336, "normal": 0.864, "dense": 1.647}
PQP_FIRST = {"sparse": 0.387, "normal": 0.975, "dense": 1.736}
FCL_FIRST = {"sparse": 0.518, "normal": 1.306, "dense": 2.559}
RAPID_ALL = {"sparse": 14.0, "normal": 47.2, "dense": 137.9}
FCL_ALL = {"sparse": 22.1, "normal": 74.8, "dense": 202.6}


def kv(path):
    out = {}
    with open(path) as fh:
        for line in fh:
            if line.startswith("RESULT") or line.startswith("BUILD"):
                for k, v in re.findall(r"(\w+)=(\S+)", line):
                    out[line.split()[0] + "." + k] = v
    return out


def med(paths, key):
    vals = []
    for p in paths:
        d = kv(p)
        if key in d:
            vals.append(float(d[key]))
    return statistics.median(vals) if vals else None


def runs(d, prefix, dens, bv, top):
    return sorted(glob.glob(os.path.join(d, "%s_%s_%s_%s_*.log" % (prefix, dens, bv, top))))


def fmt(x, nd=3):
    return "–" if x is None else ("%.*f" % (nd, x))


def main():
    d, svg = sys.argv[1], sys.argv[2]
    combos = [(bv, top) for bv in ("obb", "kdop18", "aabb") for top in ("topdown", "components")]
    first = {}
    for model, prefix in (("bunny", "first"), ("ant", "ant_first")):
        print("\n### %s, first contact: CPU ms per step (median of runs)\n" % model)
        print("| system | " + " | ".join(DENS) + " | runs |")
        print("|---|" + "---|" * (len(DENS) + 1))
        if model == "bunny":
            for name, t in (("RAPID 2.01", RAPID_FIRST), ("PQP 1.3", PQP_FIRST), ("FCL 0.7 OBB", FCL_FIRST)):
                print("| %s (issue) | %s | – |" % (name, " | ".join(fmt(t[x]) for x in DENS)))
        for bv, top in combos:
            row = []
            n = 0
            for x in DENS:
                p = runs(d, prefix, x, bv, top)
                n = max(n, len(p))
                v = med(p, "RESULT.ms_per_step")
                first[(model, x, bv, top)] = v
                row.append(v)
            if n:
                print("| ours %s %s | %s | %d |" % (bv, top, " | ".join(fmt(v) for v in row), n))
    for model, prefix in (("bunny", "all"), ("ant", "ant_all")):
        print("\n### %s, all contacts: CPU ms per step (median of runs; first 300 steps)\n" % model)
        print("| system | " + " | ".join(DENS) + " | contacts per step (sparse/normal/dense) |")
        print("|---|---|---|---|---|")
        if model == "bunny":
            for name, t in (("RAPID (issue, 5000 steps)", RAPID_ALL), ("FCL OBB (issue, 5000 steps)", FCL_ALL)):
                print("| %s | %s | – |" % (name, " | ".join(fmt(t[x], 1) for x in DENS)))
        for bv, top in combos:
            row, cs = [], []
            for x in DENS:
                p = runs(d, prefix, x, bv, top)
                row.append(med(p, "RESULT.ms_per_step"))
                c = med(p, "RESULT.contacts")
                s = med(p, "RESULT.steps")
                cs.append(None if c is None else c / s)
            if any(v is not None for v in row):
                print("| ours %s %s | %s | %s |" % (bv, top, " | ".join(fmt(v, 1) for v in row),
                                                    " / ".join(fmt(c, 0) for c in cs)))
    for model, prefix in (("bunny", "build"), ("ant", "ant_build")):
        print("\n### %s, build (median of 11 or 21 builds)\n" % model)
        print("| system | build ms | nodes | depth | volume sum | components | decompose ms |")
        print("|---|---|---|---|---|---|---|")
        if model == "bunny":
            print("| RAPID (issue) | 46 | – | – | 4144.1 | – | – |")
            print("| PQP (issue) | 35 | – | – | 4231.5 | – | – |")
        for bv, top in combos:
            p = os.path.join(d, "%s_%s_%s.log" % (prefix, bv, top))
            if not os.path.exists(p):
                continue
            k = kv(p)
            print("| ours %s %s | %s | %s | %s | %s | %s | %s |" % (
                bv, top, k.get("BUILD.build_ms_med"), k.get("BUILD.nodes"), k.get("BUILD.depth"),
                k.get("BUILD.volume_sum"), k.get("BUILD.components"), k.get("BUILD.decompose_ms")))
    print("\n### box tests per step, first contact (exact counts, no noise)\n")
    print("| model | bv | top | sparse | normal | dense |")
    print("|---|---|---|---|---|---|")
    tests = {}
    for model, prefix in (("bunny", "first"), ("ant", "ant_first")):
        for bv, top in combos:
            row = []
            for x in DENS:
                p = runs(d, prefix, x, bv, top)
                bt, st = med(p, "RESULT.bv_tests"), med(p, "RESULT.steps")
                v = None if bt is None else bt / st
                tests[(model, x, bv, top)] = v
                row.append(v)
            if any(v is not None for v in row):
                print("| %s | %s | %s | %s |" % (model, bv, top, " | ".join(fmt(v, 0) for v in row)))
    print("\n### component-guided against top-down: box tests per step\n")
    print("| model | bv | sparse | normal | dense |")
    print("|---|---|---|---|---|")
    for model in ("bunny", "ant"):
        for bv in ("obb", "kdop18", "aabb"):
            cells = []
            for x in DENS:
                a, b = tests.get((model, x, bv, "topdown")), tests.get((model, x, bv, "components"))
                cells.append("–" if not a or not b else "%+.1f%%" % (100.0 * (b / a - 1.0)))
            if any(c != "–" for c in cells):
                print("| %s | %s | %s |" % (model, bv, " | ".join(cells)))
    print("\n### component-guided against top-down: time per step and volume sum\n")
    print("| model | bv | time sparse | time normal | time dense | volume sum |")
    print("|---|---|---|---|---|---|")
    for model, bprefix in (("bunny", "build"), ("ant", "ant_build")):
        for bv in ("obb", "kdop18", "aabb"):
            cells = []
            for x in DENS:
                a, b = first.get((model, x, bv, "topdown")), first.get((model, x, bv, "components"))
                cells.append("–" if not a or not b else "%+.1f%%" % (100.0 * (b / a - 1.0)))
            pa = os.path.join(d, "%s_%s_topdown.log" % (bprefix, bv))
            pb = os.path.join(d, "%s_%s_components.log" % (bprefix, bv))
            vol = "–"
            if os.path.exists(pa) and os.path.exists(pb):
                va, vb = float(kv(pa)["BUILD.volume_sum"]), float(kv(pb)["BUILD.volume_sum"])
                vol = "%+.1f%%" % (100.0 * (vb / va - 1.0))
            if any(c != "–" for c in cells):
                print("| %s | %s | %s | %s |" % (model, bv, " | ".join(cells), vol))
    write_svg(svg, first)


def write_svg(path, first):
    series = [("RAPID 2.01 (issue)", "#999999", lambda x: RAPID_FIRST[x]),
              ("PQP 1.3 (issue)", "#bbbbbb", lambda x: PQP_FIRST[x]),
              ("FCL 0.7 OBB (issue)", "#dddddd", lambda x: FCL_FIRST[x]),
              ("ours OBB top-down", "#1f77b4", lambda x: first.get(("bunny", x, "obb", "topdown"))),
              ("ours OBB components", "#6baed6", lambda x: first.get(("bunny", x, "obb", "components"))),
              ("ours 18-DOP top-down", "#d62728", lambda x: first.get(("bunny", x, "kdop18", "topdown"))),
              ("ours 18-DOP components", "#ff9896", lambda x: first.get(("bunny", x, "kdop18", "components")))]
    W, H, left, top, bottom = 760, 360, 60, 40, 60
    vmax = max(v for _, _, f in series for x in DENS for v in [f(x)] if v is not None)
    vmax = (int(vmax / 0.5) + 1) * 0.5
    pw, ph = W - left - 200, H - top - bottom
    gw = pw / len(DENS)
    bw = gw * 0.8 / len(series)
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" '
           'font-size="12">' % (W, H),
           '<rect width="100%" height="100%" fill="white"/>',
           '<text x="%d" y="20" font-size="14">First contact, bunny_loop1 x 14 (205,744 triangles), '
           '91 pairs per step: CPU ms per step</text>' % left]
    for i in range(6):
        v = vmax * i / 5
        y = top + ph - ph * v / vmax
        out.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#eeeeee"/>' % (left, y, left + pw, y))
        out.append('<text x="%d" y="%.1f" text-anchor="end">%.2f</text>' % (left - 5, y + 4, v))
    for gi, x in enumerate(DENS):
        gx = left + gi * gw + gw * 0.1
        for si, (name, col, f) in enumerate(series):
            v = f(x)
            if v is None:
                continue
            h = ph * v / vmax
            out.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="%s"><title>%s %s: %.3f ms'
                       '</title></rect>' % (gx + si * bw, top + ph - h, bw - 1, h, col, name, x, v))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%s</text>' % (left + gi * gw + gw / 2,
                                                                         top + ph + 18, x))
    out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>' % (left, top + ph, left + pw, top + ph))
    for si, (name, col, _) in enumerate(series):
        y = top + 10 + si * 20
        out.append('<rect x="%d" y="%d" width="12" height="12" fill="%s"/>' % (left + pw + 15, y, col))
        out.append('<text x="%d" y="%d">%s</text>' % (left + pw + 32, y + 10, name))
    out.append('</svg>')
    with open(path, "w") as fh:
        fh.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
