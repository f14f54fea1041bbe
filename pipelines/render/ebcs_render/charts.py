"""Line charts as SVG, for the scaling plots of a sweep report (the paper's Fig. 7): a log x
axis for the sample count, one polyline per series, and a legend."""
from __future__ import annotations

import math
from xml.sax.saxutils import escape

COLOURS = ["#2563eb", "#dc2626", "#16a34a", "#9333ea", "#ea580c", "#0891b2", "#4b5563",
           "#db2777", "#65a30d", "#7c3aed"]


def line_chart(series, title, xlabel, ylabel, logx=True, logy=False, width=420, height=300,
               ident=None):
    """series: {label: [(x, y), ...]} (points with y None are skipped)."""
    pts = [(x, y) for s in series.values() for x, y in s if y is not None and math.isfinite(y)]
    if logy:
        pts = [(x, y) for x, y in pts if y > 0]
    if not pts:
        return ""
    tx = (lambda v: math.log10(v)) if logx else (lambda v: v)
    ty = (lambda v: math.log10(v)) if logy else (lambda v: v)
    xs, ys = [tx(x) for x, _ in pts], [ty(y) for _, y in pts]
    x0, x1 = min(xs), max(xs)
    y0, y1 = min(ys), max(ys)
    if x1 == x0:
        x0, x1 = x0 - 0.5, x1 + 0.5
    if y1 == y0:  # one value: a span relative to it (on a log axis, half a decade)
        half = 0.5 if logy else 0.5 * (abs(y0) or 1.0)
        y0, y1 = y0 - half, y1 + half
    if not logy:
        y0 = min(y0, 0.0)
    left, right, top, bottom = 56, 130, 28, 40
    pw, ph = width - left - right, height - top - bottom

    def sx(v):
        return left + (tx(v) - x0) / (x1 - x0) * pw

    def sy(v):
        return top + ph - (ty(v) - y0) / (y1 - y0) * ph

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}"' + (f' id="{escape(ident)}"' if ident else "") + ">",
           f"<title>{escape(title)}</title>",
           '<rect width="100%" height="100%" fill="#fff"/>',
           f'<text x="{left}" y="16" font-family="sans-serif" font-size="13">{escape(title)}</text>',
           f'<line x1="{left}" y1="{top + ph}" x2="{left + pw}" y2="{top + ph}" stroke="#6b7280"/>',
           f'<line x1="{left}" y1="{top}" x2="{left}" y2="{top + ph}" stroke="#6b7280"/>']
    xticks = sorted({x for x, _ in pts})
    for x in xticks:
        out.append(f'<text x="{sx(x):.1f}" y="{top + ph + 14}" font-family="sans-serif" '
                   f'font-size="9" text-anchor="middle">{x / 1000:g}k</text>')
    for k in range(5):
        v = y0 + (y1 - y0) * k / 4
        val = 10 ** v if logy else v
        y = top + ph - ph * k / 4
        out.append(f'<text x="{left - 4}" y="{y + 3:.1f}" font-family="sans-serif" font-size="9" '
                   f'text-anchor="end">{val:.3g}</text>')
    out.append(f'<text x="{left + pw / 2}" y="{height - 6}" font-family="sans-serif" font-size="10" '
               f'text-anchor="middle">{escape(xlabel)}</text>')
    out.append(f'<text x="12" y="{top + ph / 2}" font-family="sans-serif" font-size="10" '
               f'text-anchor="middle" transform="rotate(-90 12 {top + ph / 2})">{escape(ylabel)}</text>')
    for i, (label, s) in enumerate(series.items()):
        c = COLOURS[i % len(COLOURS)]
        good = [(x, y) for x, y in s if y is not None and math.isfinite(y) and (y > 0 or not logy)]
        if not good:
            continue
        d = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in good)
        out.append(f'<polyline fill="none" stroke="{c}" stroke-width="1.6" points="{d}" '
                   f'data-series="{escape(label)}"/>')
        for x, y in good:
            out.append(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="2.2" fill="{c}"/>')
        ly = top + 10 + 13 * i
        out.append(f'<line x1="{left + pw + 8}" y1="{ly}" x2="{left + pw + 22}" y2="{ly}" '
                   f'stroke="{c}" stroke-width="2"/><text x="{left + pw + 26}" y="{ly + 3}" '
                   f'font-family="sans-serif" font-size="9">{escape(label)}</text>')
    out.append("</svg>")
    return "".join(out)


def scaling_charts(rows, stages):
    """The four Fig. 7 plots from ebcs_sweep.scaling.build_table rows."""
    threads = sorted({r["threads"] for r in rows})
    by = {t: sorted((r for r in rows if r["threads"] == t), key=lambda r: r["samples"]) for t in threads}
    time_series = {f"{st} ({t} thr)": [(r["samples"], r[f"{st}_s"]) for r in by[t]]
                   for t in threads for st in stages}
    mem = {f"{t} thr": [(r["samples"], r["peak_rss_mb"]) for r in by[t]] for t in threads}
    energy = {f"{t} thr": [(r["samples"], r["energy_mean"]) for r in by[t]] for t in threads}
    ratio = {f"{t} thr": [(r["samples"], r["ratio_to_largest_mean"]) for r in by[t]] for t in threads}
    return [
        line_chart(time_series, "time by stage", "samples s", "seconds", logy=True, ident="fig7-time"),
        line_chart(mem, "peak memory of a stage job", "samples s", "MB", ident="fig7-memory"),
        line_chart(energy, "best escape energy (mean)", "samples s", "energy", ident="fig7-energy"),
        line_chart(ratio, "energy / energy at the largest s", "samples s", "ratio", ident="fig7-ratio"),
    ]
