"""The charts of a sweep, with matplotlib (figures.py): the paper's Fig. 7 from a scaling
sweep (one figure, drawn here for the sweep's report and for scripts/plot-scaling.py), and
the sweep report's summary charts of the best escape energy against a gripper parameter or
a direction.

Fig. 7 (fig7_figure) has four panels, each an axes group with its id: fig7-time (seconds per
stage against samples, log-log, mean and sd over parts and seeds), fig7-memory (the peak
memory of a job against samples, log-log), fig7-energy (the best cage's escape energy per
part against samples, mean and min-max over the seeds) and fig7-ratio (the same as a ratio
to the value at the largest sample count). Every series is a <g id> group with data-series
(its label) and data-points (its points, one <use> each); complete cages (no finite value)
sit in a marked band at the top of an energy panel."""
from __future__ import annotations

import math

from . import figures

LINESTYLES = ["-", "--", ":", "-."]


def _positive(values):
    return [v for v in values if v is not None and math.isfinite(v) and v > 0]


def _no_data(ax, text="no data"):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="#6b7280")
    ax.set_xticks([])
    ax.set_yticks([])


def _log_span(values, margin=1.25):
    vs = _positive(values)
    if not vs:
        return None
    lo, hi = min(vs) / margin, max(vs) * margin
    return lo, hi


def _samples_axis(ax, samples):
    lo, hi = _log_span(samples, 1.2) or (1.0, 10.0)
    figures.log_axis(ax, "x", lo, hi, samples=True)
    ax.set_xlim(lo, hi)
    ax.set_xlabel("samples s")


def _dodge(x, i, n):
    """x moved a little on the log axis so that the error bars of n series do not overlap
    (all of them within 5% of a decade)."""
    step = min(0.012, 0.05 / max(n, 1))
    return x * 10 ** (step * (i - (n - 1) / 2))


def _time_panel(ax, rows, stages, groups):
    threads = sorted({r["threads"] for r in rows})
    values = []
    for k, t in enumerate(threads):
        rs = sorted((r for r in rows if r["threads"] == t), key=lambda r: r["samples"])
        for i, st in enumerate(stages):
            pts = [(r["samples"], r.get(f"{st}_s"), r.get(f"{st}_s_sd") or 0.0) for r in rs]
            pts = [p for p in pts if p[1] is not None and math.isfinite(p[1]) and p[1] > 0]
            if not pts:
                continue
            gid = f"fig7-time-{st}-t{t}"
            label = f"{st} ({t} thr)"
            # sd bars kept on the log axis: at most down to a tenth of the mean.
            lower = [min(sd, 0.9 * y) for _, y, sd in pts]
            eb = ax.errorbar([p[0] for p in pts], [p[1] for p in pts],
                             yerr=[lower, [p[2] for p in pts]], marker="o", ms=3.5, lw=1.2,
                             capsize=2, elinewidth=0.7, color=figures.COLOURS[i % 10],
                             ls=LINESTYLES[k % len(LINESTYLES)], label=label)
            eb.lines[0].set_gid(gid)
            groups[gid] = {"data-series": label, "data-stage": st, "data-threads": t,
                           "data-points": len(pts)}
            values += [p[1] - lw for p, lw in zip(pts, lower)] + [p[1] + p[2] for p in pts]
    if not _log_y(ax, values, "no stage times"):
        return
    ax.set_ylabel("seconds (mean, sd bars)")
    ax.set_title("time by stage")
    ax.legend(fontsize=7, ncol=2 if len(groups) > 5 else 1)


def _log_y(ax, values, empty_text):
    """A log y axis with round ticks over `values`; False (and the panel says `empty_text`)
    when there is nothing to draw."""
    span = _log_span(values)
    if span is None:
        _no_data(ax, empty_text)
        return False
    figures.log_axis(ax, "y", *span)
    ax.set_ylim(*span)
    return True


def _memory_panel(ax, rows, groups):
    threads = sorted({r["threads"] for r in rows})
    values = []
    for k, t in enumerate(threads):
        pts = sorted((r["samples"], r.get("peak_rss_mb")) for r in rows if r["threads"] == t)
        pts = [p for p in pts if p[1] is not None and math.isfinite(p[1]) and p[1] > 0]
        if not pts:
            continue
        gid = f"fig7-memory-t{t}"
        label = f"{t} thr"
        line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", ms=3.5, lw=1.2,
                        color=figures.COLOURS[k % 10], ls=LINESTYLES[k % len(LINESTYLES)],
                        label=label)
        line.set_gid(gid)
        groups[gid] = {"data-series": label, "data-threads": t, "data-points": len(pts)}
        values += [p[1] for p in pts]
    if not _log_y(ax, values, "no memory figures"):
        return
    ax.set_ylabel("MB")
    ax.set_title("peak memory of a job")
    ax.legend(fontsize=7)


def part_series(part_rows, rows):
    """[(label, [row, ...] by samples)]: one series per part (and gripper, and direction set
    where there are several) at the smallest thread count (the results do not depend on it);
    without part rows, the mean over the parts as one series."""
    if not part_rows:
        t0 = min((r["threads"] for r in rows), default=None)
        rs = sorted((r for r in rows if r["threads"] == t0), key=lambda r: r["samples"])
        return [("all parts (mean)", rs)] if rs else []
    t0 = min(r["threads"] for r in part_rows)
    grippers = {r["gripper"] for r in part_rows}
    sets = {r.get("direction_set", "") for r in part_rows}
    series = {}
    for r in part_rows:
        if r["threads"] != t0:
            continue
        label = r["part"]
        if len(grippers) > 1:
            label += f" / {r['gripper']}"
        if len(sets) > 1:
            label += f" / {r.get('direction_set', '')}"
        series.setdefault(label, []).append(r)
    return [(k, sorted(v, key=lambda r: r["samples"])) for k, v in series.items()]


def _energy_panel(ax, series, key, gid_base, groups, ratio=False):
    """Mean over the seeds with min-max bars (sd where there are no min and max columns);
    series whose seeds all found complete cages at some s sit in the top band there."""
    finite, band_pts = [], []
    n = len(series)
    drawn = []
    for i, (label, rs) in enumerate(series):
        pts, inf_pts = [], []
        for r in rs:
            m = r.get(f"{key}_mean")
            if m is not None and math.isfinite(m):
                lo = r.get(f"{key}_min")
                hi = r.get(f"{key}_max")
                if lo is None or hi is None:
                    sd = r.get(f"{key}_sd") or 0.0
                    lo, hi = m - sd, m + sd
                pts.append((r["samples"], m, lo, hi))
            elif not ratio and r.get("complete_cages"):
                inf_pts.append(r["samples"])
        drawn.append((i, label, pts, inf_pts))
        finite += [v for p in pts for v in p[1:]]
        band_pts += inf_pts
    if ratio:
        finite.append(1.0)
    span = figures.span(finite)
    if span is None and not band_pts:
        _no_data(ax, "no finite escape energy" if not ratio else "no ratio (no finite pair)")
        return []
    lo, hi = span or (0.0, 1.0)
    if not ratio:
        lo = min(lo, 0.0)
    band_y = figures.inf_band(ax, lo, hi, "complete\ncage", gid=f"{gid_base}-inf-band") \
        if band_pts else None
    if band_y is None:
        ax.set_ylim(lo, hi)
    figures.linear_axis(ax, "y", lo, hi)
    if ratio:
        ax.axhline(1.0, color="#6b7280", lw=0.8, zorder=1)
    handles = []
    for i, label, pts, inf_pts in drawn:
        colour = figures.COLOURS[i % 10]
        gid = f"{gid_base}-p{i}"
        if pts:
            xs = [_dodge(p[0], i, n) for p in pts]
            ys = [p[1] for p in pts]
            err = [[max(0.0, p[1] - p[2]) for p in pts], [max(0.0, p[3] - p[1]) for p in pts]]
            eb = ax.errorbar(xs, ys, yerr=err, marker="o", ms=3.5, lw=1.1, capsize=2,
                             elinewidth=0.7, color=colour, label=label)
            eb.lines[0].set_gid(gid)
            handles.append(eb)
        else:
            handles.append(ax.plot([], [], marker="o", ms=3.5, color=colour, label=label,
                                   gid=gid)[0])
        groups[gid] = {"data-series": label, "data-points": len(pts)}
        if inf_pts:
            g2 = f"{gid}-inf"
            ax.plot([_dodge(x, i, n) for x in inf_pts], [band_y] * len(inf_pts), ls="none",
                    marker="^", ms=5, color=colour, gid=g2)
            groups[g2] = {"data-series": label, "data-points": len(inf_pts)}
    return handles


@figures.styled
def fig7_figure(rows, stages, part_rows=None):
    """The paper's Fig. 7 from ebcs_sweep.scaling: build_table's rows (per samples and
    threads) for time and memory, build_part_table's rows (per part) for the escape energy.
    Returns (figure, {gid: data attributes})."""
    series = part_series(part_rows, rows)
    ncol = 3 if max((len(label) for label, _ in series), default=0) <= 40 else 2
    legend_in = 0.18 * (math.ceil(len(series) / ncol) + 1) if series else 0.0
    fig = figures.figure(11.0, 8.0 + legend_in)
    grid = fig.add_gridspec(3, 2, height_ratios=[4.0, 4.0, max(legend_in, 0.01)])
    axes = grid[:2, :].subgridspec(2, 2).subplots()
    lax = fig.add_subplot(grid[2, :])
    lax.axis("off")
    groups = {}
    samples = [r["samples"] for r in rows] + [r["samples"] for r in part_rows or []]
    ids = ["fig7-time", "fig7-memory", "fig7-energy", "fig7-ratio"]
    for ax, ident in zip(axes.flat, ids):
        ax.set_gid(ident)
        _samples_axis(ax, samples)
    _time_panel(axes[0, 0], rows, stages, groups)
    _memory_panel(axes[0, 1], rows, groups)
    axes[1, 0].set_title("best escape energy per part (mean, min-max over seeds)")
    axes[1, 0].set_ylabel("escape energy")
    handles = _energy_panel(axes[1, 0], series, "energy", "fig7-energy", groups)
    handles = _energy_panel(axes[1, 1], series, "ratio_to_largest", "fig7-ratio", groups,
                            ratio=True) or handles
    axes[1, 1].set_title("escape energy / energy at the largest s")
    axes[1, 1].set_ylabel("ratio (mean, min-max over seeds)")
    if handles:
        lax.legend(handles, [label for label, _ in series], fontsize=7.5, loc="upper center",
                   ncol=ncol, frameon=False, borderaxespad=0,
                   title="escape energy and ratio: per part (mean over the seeds, bars min-max)",
                   title_fontsize=7.5)
    return fig, groups


@figures.styled
def scaling_charts(rows, stages, part_rows=None):
    """Fig. 7 as inline SVG (a list of one chart, for the sweep's report)."""
    if not rows:
        return []
    fig, groups = fig7_figure(rows, stages, part_rows)
    return [figures.svg_text(fig, ident="fig7", title="the paper's Fig. 7: scaling with the "
                             "sample count", groups=groups, attrs={"data-figure": "fig7"})]


@figures.styled
def energy_chart(series, ident, title, xlabel, ylabel="best escape energy", categories=None,
                 logx=False):
    """Best escape energy against x: series [(label, [(x, best, lo, hi), ...])], x numbers
    (or indices into categories, shown as their names), best the highest over the cells at
    x (inf: a complete cage, drawn in the top band), lo-hi the spread of the cells' finite
    values (a bar). Each series is <g id="IDENT-s<i>" data-series data-points> (its finite
    points) and IDENT-s<i>-inf (its complete cages). Returns inline SVG, or "" when no series
    has a point."""
    if not any(pts for _, pts in series):
        return ""
    many = len(series) > 1
    ncol = 1 if max(len(label) for label, _ in series) > 28 else 2
    legend_in = 0.17 * math.ceil(len(series) / ncol) + 0.1 if many else 0.0
    fig = figures.figure(5.4, 3.4 + legend_in)
    if many:
        ax, lax = fig.subplots(2, 1, gridspec_kw={"height_ratios": [3.4, legend_in]})
        lax.axis("off")
    else:
        ax = fig.add_subplot()
    ax.set_gid(f"{ident}-axes")
    finite = [v for _, pts in series for p in pts for v in p[1:] if v is not None]
    has_inf = any(math.isinf(p[1]) for _, pts in series for p in pts)
    span = figures.span(finite)
    lo, hi = span or (0.0, 1.0)
    lo = min(lo, 0.0)
    band_y = figures.inf_band(ax, lo, hi, "complete\ncage", gid=f"{ident}-inf-band") \
        if has_inf else None
    if band_y is None:
        ax.set_ylim(lo, hi)
    figures.linear_axis(ax, "y", lo, hi)
    xs_all = [p[0] for _, pts in series for p in pts]
    if categories:
        ax.set_xticks(range(len(categories)))
        ax.set_xticklabels(categories, rotation=30 if len(categories) > 6 else 0,
                           ha="right" if len(categories) > 6 else "center")
        ax.set_xlim(-0.5, len(categories) - 0.5)
    elif logx:
        lo_x, hi_x = _log_span(xs_all, 1.2) or (1.0, 10.0)
        figures.log_axis(ax, "x", lo_x, hi_x)
        ax.set_xlim(lo_x, hi_x)
    else:
        sx = figures.span(xs_all)
        figures.linear_axis(ax, "x", *sx)
        ax.set_xlim(*sx)
    groups, handles = {}, []
    for i, (label, pts) in enumerate(series):
        colour = figures.COLOURS[i % 10]
        pts = sorted(pts)
        fin = [p for p in pts if math.isfinite(p[1])]
        inf = [p for p in pts if math.isinf(p[1])]
        gid = f"{ident}-s{i}"
        if fin:
            err = [[max(0.0, p[1] - (p[2] if p[2] is not None else p[1])) for p in fin],
                   [max(0.0, (p[3] if p[3] is not None else p[1]) - p[1]) for p in fin]]
            eb = ax.errorbar([p[0] for p in fin], [p[1] for p in fin], yerr=err, marker="o",
                             ms=4, lw=1.1, capsize=2, elinewidth=0.7, color=colour, label=label)
            eb.lines[0].set_gid(gid)
            handles.append(eb)
        else:
            handles.append(ax.plot([], [], marker="o", ms=4, color=colour, label=label,
                                   gid=gid)[0])
        groups[gid] = {"data-series": label, "data-points": len(fin)}
        if inf:
            # Side by side in the band where several series have a complete cage at one x.
            off = 0.012 * (i - (len(series) - 1) / 2)
            if logx:
                xi = [p[0] * 10 ** off for p in inf]
            else:
                width = len(categories) if categories else (max(xs_all) - min(xs_all) or 1.0)
                xi = [p[0] + off * width for p in inf]
            ax.plot(xi, [band_y] * len(inf), ls="none", marker="^", ms=5.5,
                    color=colour, gid=f"{gid}-inf")
            groups[f"{gid}-inf"] = {"data-series": label, "data-points": len(inf)}
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if many:
        lax.legend(handles, [label for label, _ in series], loc="upper left", ncol=ncol,
                   fontsize=7, frameon=False, borderaxespad=0)
    return figures.svg_text(fig, ident=ident, title=title, groups=groups,
                            attrs={"data-figure": "energy-chart"})
