#!/usr/bin/env python3
"""Where and whether the pressure-velocity coupling stalls (docs/rans.md, "The fine O-O grid").

    python3 stall_diagnostics.py rule RESIDUALS.csv [LEVEL]
        the automatic pressure relaxation's stall rule (rans continuity_stalled, StallRule
        defaults) on a hullopt rans residuals.csv: the first iteration it fires at and the
        largest 50-iteration window minimum of the continuity residual from iteration 150 on.
    python3 stall_diagnostics.py where FIELDS.vts I_FORE K_WALL
        shares of the continuity residual (|mass_imbalance| V, i.e. |sum of the face fluxes|) in
        the cells i < I_FORE and k < K_WALL (k = 0 the wall), the worst cell, its |u|, and the
        share of cells with |u| > 1.1 U0.

    python3 stall_diagnostics.py grid GRID.vts
        interior-face non-orthogonality (angle between the area vector and the centre-to-centre
        vector: the largest, and the share above 60 degrees) and the largest neighbour volume
        ratio per grid direction.

Reads the ascii .vts that hullopt rans writes (pure Python, no numpy: ~20 s for 570k cells).
"""
import csv
import math
import re
import sys

START, WINDOW, LEVEL, PROGRESS = 150, 50, 1e-2, 0.5


def rule(path, level):
    m = [float(r["mass"]) for r in csv.DictReader(open(path))]
    first, worst = 0, 0.0
    for n in range(START, len(m) + 1):
        recent, before = min(m[n - WINDOW:n]), min(m[:n - WINDOW])
        worst = max(worst, recent)
        if not first and recent > level and recent > PROGRESS * before:
            first = n
    print("iterations %d; largest window minimum from %d on: %.3e (level %.3g); fires at %s"
          % (len(m), START, worst, level, first or "never"))


def where(path, i_fore, k_wall):
    txt = open(path).read()
    ext = list(map(int, re.search(r'WholeExtent="([^"]+)"', txt).group(1).split()))
    ni, nj, nk = ext[1], ext[3], ext[5]

    def arr(name):
        m = re.search(r'<DataArray[^>]*Name="%s"[^>]*>(.*?)</DataArray>' % name, txt, re.S)
        return list(map(float, m.group(1).split()))

    mi, vel = arr("mass_imbalance"), arr("velocity")
    pts = re.search(r"<Points>\s*<DataArray[^>]*>(.*?)</DataArray>", txt, re.S)
    p = list(map(float, pts.group(1).split()))

    def pt(i, j, k):
        b = 3 * (i + (ni + 1) * (j + (nj + 1) * k))
        return p[b:b + 3]

    def edge(i, j, k, d):
        a = [i, j, k]
        a[d] += 1
        return math.dist(pt(*a), pt(i, j, k))

    tot = fore = wall = 0.0
    fast = 0
    best = (0.0, None)
    for c in range(len(mi)):
        i, j, k = c % ni, (c // ni) % nj, c // (ni * nj)
        s = abs(mi[c]) * edge(i, j, k, 0) * edge(i, j, k, 1) * edge(i, j, k, 2)
        tot += s
        fore += s if i < i_fore else 0.0
        wall += s if k < k_wall else 0.0
        fast += 1 if math.sqrt(sum(vel[3 * c + q] ** 2 for q in range(3))) > 1.1 else 0
        if s > best[0]:
            best = (s, (i, j, k))
    i, j, k = best[1]
    c = i + ni * (j + nj * k)
    centre = [sum(pt(i + a, j + b, k + e)[q] for a in (0, 1) for b in (0, 1) for e in (0, 1)) / 8
              for q in range(3)]
    speed = math.sqrt(sum(vel[3 * c + q] ** 2 for q in range(3)))
    print("cells %d x %d x %d; share i < %d: %.3f, k < %d: %.3f; |u| > 1.1: %.2f %% of the cells"
          % (ni, nj, nk, i_fore, fore / tot, k_wall, wall / tot, 100.0 * fast / len(mi)))
    print("worst cell (%d, %d, %d) at %s m, |u| %.2f, %.3f m from its wall point"
          % (i, j, k, ", ".join("%.3f" % x for x in centre), speed, math.dist(centre, pt(i, j, 0))))


def read_points(path):
    txt = open(path).read()
    ext = list(map(int, re.search(r'WholeExtent="([^"]+)"', txt).group(1).split()))
    pts = re.search(r"<Points>\s*<DataArray[^>]*>(.*?)</DataArray>", txt, re.S)
    return ext[1], ext[3], ext[5], list(map(float, pts.group(1).split()))


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def grid(path):
    ni, nj, nk, p = read_points(path)
    n = (ni, nj, nk)

    def pt(i, j, k):
        b = 3 * (i + (ni + 1) * (j + (nj + 1) * k))
        return (p[b], p[b + 1], p[b + 2])

    def corners(i, j, k):
        return [pt(i + a, j + b, k + c) for c in (0, 1) for b in (0, 1) for a in (0, 1)]

    centre, volume = {}, {}
    for k in range(nk):
        for j in range(nj):
            for i in range(ni):
                c = corners(i, j, k)
                xc = tuple(sum(q[r] for q in c) / 8 for r in range(3))
                v = 0.0  # divergence theorem over the six faces (diagonal area vectors)
                for f in ((0, 2, 6, 4), (1, 3, 7, 5), (0, 1, 5, 4), (2, 3, 7, 6), (0, 1, 3, 2),
                          (4, 5, 7, 6)):
                    q = [c[x] for x in f]
                    s_f = cross(sub(q[2], q[0]), sub(q[3], q[1]))
                    fc = tuple(sum(x[r] for x in q) / 4 for r in range(3))
                    v += abs(dot(s_f, sub(fc, xc))) / 6.0
                centre[(i, j, k)], volume[(i, j, k)] = xc, v / 3.0
    for d in range(3):
        worst, over, faces, ratio = 0.0, 0, 0, 1.0
        for (i, j, k), xc in centre.items():
            lo = [i, j, k]
            lo[d] -= 1
            if lo[d] < 0:
                continue
            lo = tuple(lo)
            if d == 0:
                q = [pt(i, j, k), pt(i, j + 1, k), pt(i, j + 1, k + 1), pt(i, j, k + 1)]
            elif d == 1:
                q = [pt(i, j, k), pt(i + 1, j, k), pt(i + 1, j, k + 1), pt(i, j, k + 1)]
            else:
                q = [pt(i, j, k), pt(i + 1, j, k), pt(i + 1, j + 1, k), pt(i, j + 1, k)]
            s_f = cross(sub(q[2], q[0]), sub(q[3], q[1]))
            sn = math.sqrt(dot(s_f, s_f))
            if sn < 1e-14:
                continue  # polar (zero-area) face
            dv = sub(xc, centre[lo])
            cosv = abs(dot(s_f, dv)) / (sn * math.sqrt(dot(dv, dv)))
            ang = math.degrees(math.acos(min(1.0, cosv)))
            faces += 1
            over += 1 if ang > 60.0 else 0
            worst = max(worst, ang)
            v1, v2 = volume[(i, j, k)], volume[lo]
            if min(v1, v2) > 0.0:
                ratio = max(ratio, max(v1, v2) / min(v1, v2))
        print("direction %d (%d cells): faces %d, non-orthogonality max %.1f deg, above 60 deg "
              "%.2f %%, largest volume ratio %.2f" % (d, n[d], faces, worst, 100.0 * over / faces,
                                                      ratio))


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "rule":
        rule(sys.argv[2], float(sys.argv[3]) if len(sys.argv) > 3 else LEVEL)
    elif len(sys.argv) == 3 and sys.argv[1] == "grid":
        grid(sys.argv[2])
    elif len(sys.argv) == 5 and sys.argv[1] == "where":
        where(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
    else:
        sys.exit(__doc__)
