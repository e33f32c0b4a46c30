#!/usr/bin/env python3
"""SVG of the one-sided wake deficit test (test_selfprop_vortex, OneSidedWakeDeficit...):
panel loads and induced velocities around the disk, strip momentum against vortex induction.

HULLOPT_VORTEX_CSV=deficit.csv build/tests/selfprop/test_selfprop_vortex \
    --gtest_filter='*Deficit*' && python3 tests/selfprop/plot_vortex_deficit.py deficit.csv out.svg
"""
import csv
import sys

rows = list(csv.DictReader(open(sys.argv[1])))
out = sys.argv[2]
W, H = 760, 620
colours = {0: "#1f77b4", 2: "#2ca02c", 4: "#d62728"}


def series(ir, key):
    pts = [(float(r["theta_deg"]), float(r[key])) for r in rows if int(r["ir"]) == ir]
    return sorted(pts)


def radius(ir):
    return float(next(r for r in rows if int(r["ir"]) == ir)["r_over_R"])


svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
       f'font-family="sans-serif" font-size="12">', f'<rect width="{W}" height="{H}" fill="white"/>']


def panel(y0, h, ylo, yhi, title, curves, ylabel):
    x0, w = 70, W - 100
    X = lambda t: x0 + w * t / 360.0
    Y = lambda v: y0 + h - h * (v - ylo) / (yhi - ylo)
    svg.append(f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="black"/>')
    svg.append(f'<text x="{x0}" y="{y0 - 8}">{title}</text>')
    for t in range(0, 361, 45):
        svg.append(f'<line x1="{X(t)}" y1="{y0 + h}" x2="{X(t)}" y2="{y0 + h + 4}" stroke="black"/>')
        svg.append(f'<text x="{X(t) - 10}" y="{y0 + h + 17}">{t}</text>')
    n = 5
    for k in range(n + 1):
        v = ylo + (yhi - ylo) * k / n
        svg.append(f'<line x1="{x0 - 4}" y1="{Y(v)}" x2="{x0 + w}" y2="{Y(v)}" stroke="#ddd"/>')
        svg.append(f'<text x="{x0 - 44}" y="{Y(v) + 4}">{v:.2f}</text>')
    svg.append(f'<text x="{x0 + w / 2 - 120}" y="{y0 + h + 32}">θ [deg] from the top toward '
               f'starboard (clockwise screw: blade moves to +θ)</text>')
    svg.append(f'<text transform="translate(16,{y0 + h / 2 + 60}) rotate(-90)">{ylabel}</text>')
    for pts, colour, dash, label in curves:
        d = " ".join(f"{X(t):.1f},{Y(v):.1f}" for t, v in pts)
        svg.append(f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="1.8" '
                   f'stroke-dasharray="{dash}"/>')
    return X, Y


# Top: p_T over the strip's momentum mean.
curves = []
for ir in (0, 2, 4):
    m = series(ir, "pt_momentum")
    v = series(ir, "pt_vortex")
    mean = sum(p for _, p in m) / len(m)
    curves.append(([(t, p / mean) for t, p in m], colours[ir], "6,4", ""))
    curves.append(([(t, p / mean) for t, p in v], colours[ir], "", ""))
va = series(0, "va")
curves.append((va, "#888", "2,3", ""))
panel(40, 220, 0.55, 1.35, "thrust per area p_T / strip mean (momentum); grey dotted: inflow V_a/V",
      curves, "p_T / mean")
# Bottom: induced velocities at r/R 0.58.
ir = 2
curves = [(series(ir, "ua_momentum"), "#1f77b4", "6,4", ""), (series(ir, "ua_vortex"), "#1f77b4", "", ""),
          (series(ir, "ut_momentum"), "#d62728", "6,4", ""), (series(ir, "ut_vortex"), "#d62728", "", "")]
panel(340, 220, 0.0, 1.0, f"induced velocity / V at r/R {radius(ir):.3f}: axial (blue), "
      "tangential (red)", curves, "u / V")
ly = 600
svg.append(f'<text x="70" y="{ly}">dashed: strip momentum; solid: vortex induction; top: r/R '
           f'{radius(0):.3f} (blue), {radius(2):.3f} (green), {radius(4):.3f} (red)</text>')
svg.append("</svg>")
open(out, "w").write("\n".join(svg))
