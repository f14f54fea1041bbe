"""The charts of the reports, drawn with matplotlib (Debian's python3-matplotlib, backend Agg)
and kept as SVG text, so a report stays one self-contained file: the persistence diagram of a
run (pictures.diagram_svg), the paper's Fig. 7 and the sweep's summary charts (charts.py).

The SVG is made deterministic and small: a fixed svg.hashsalt (the ids of clip paths and
markers are hashes of their content), text kept as text (svg.fonttype none), no date or other
metadata, no XML prologue; the ids matplotlib numbers by artist (figure_1, line2d_3, ...) are
dropped, and so are xlink (href in its place) and its global style rule, so that several
charts inline in one page neither clash nor restyle the page. What a test or a script reads
back is tagged with an artist's gid, which becomes the id of its <g>, and svg_text adds
data-* attributes to those groups: a series' points are the <use> elements in its group."""
from __future__ import annotations

import io
import math
import re
from xml.sax.saxutils import escape, quoteattr

RC = {
    "svg.hashsalt": "ebcs",
    "svg.fonttype": "none",
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "path.simplify": False,  # every point stays a point (tests count them)
}
METADATA = {"Date": None, "Creator": None, "Format": None, "Type": None}
# Series colours (tab10 with its grey last); a series keeps its colour in every panel.
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#bcbd22", "#17becf", "#7f7f7f"]
INF_BAND = "#eef0f3"

def _matplotlib():
    try:
        import matplotlib
    except ImportError as e:  # pragma: no cover - the set-up installs it
        raise ImportError("ebcs-render needs Debian's python3-matplotlib "
                          "(apt-get install python3-matplotlib)") from e
    return matplotlib


def styled(fn):
    """fn run with the reports' rcParams (a context: the process's own rcParams, a notebook's
    say, are left as they are). Every function here that makes or saves a figure uses it."""
    import functools

    @functools.wraps(fn)
    def run(*args, **kw):
        with _matplotlib().rc_context(RC):
            return fn(*args, **kw)
    return run


def figure(width_in, height_in, layout="constrained"):
    """A matplotlib Figure (no pyplot: no backend is chosen for the process, no figure is kept
    open; savefig draws SVG and PNG with matplotlib's own canvases). Call it, and draw on it,
    inside a styled function."""
    _matplotlib()
    from matplotlib.figure import Figure
    return Figure(figsize=(width_in, height_in), layout=layout)


_AUTO_ID = re.compile(r' id="[A-Za-z0-9.]+_\d+"')
_USE_AT = re.compile(r'(<use href="#[^"]+") x="([-0-9.e]+)" y="([-0-9.e]+)"')
_USE_RUN = re.compile(r'<g((?: clip-path="[^"]*")?)>((?:<use [^>]*/>)+)</g>')
_STYLE = re.compile(r' style="([^"]*)"')


def _coord(m):
    return f'{m.group(1)} x="{float(m.group(2)):.2f}" y="{float(m.group(3)):.2f}"'


def _hoist(m):
    """A run of marks (<use>) of one style: the style once, on their group."""
    styles = set(_STYLE.findall(m.group(2)))
    if len(styles) != 1 or m.group(2).count("<use") != m.group(2).count(" style="):
        return m.group(0)
    style = styles.pop()
    return f'<g{m.group(1)} style="{style}">' + _STYLE.sub("", m.group(2)) + "</g>"


def compact(s):
    """Marks at 0.01 pt, and the style of a run of like marks written once."""
    return _USE_RUN.sub(_hoist, _USE_AT.sub(_coord, s))


@styled
def svg_text(fig, ident=None, title=None, groups=None, attrs=None):
    """The figure as inline SVG text. ident: the <svg>'s id; title: its
    <title>; groups: {gid: {attribute: value}} added to the <g id="gid"> of those artists;
    attrs: more attributes of the <svg> element."""
    buf = io.StringIO()
    fig.savefig(buf, format="svg", metadata=METADATA)
    s = buf.getvalue()
    s = s[s.index("<svg"):]
    s = s.replace(' xmlns:xlink="http://www.w3.org/1999/xlink"', "").replace("xlink:href=", "href=")
    s = re.sub(r'\s*<style type="text/css">[^<]*</style>', "", s)
    s = re.sub(r"<!--.*?-->", "", s, flags=re.S)
    s = re.sub(r"\n\s*", "", s)
    s = _AUTO_ID.sub("", s)
    s = compact(s.replace("<defs></defs>", ""))
    head = ""
    if ident:
        head += f" id={quoteattr(ident)}"
    for k, v in (attrs or {}).items():
        head += f" {k}={quoteattr(str(v))}"
    s = s.replace("<svg", "<svg" + head, 1)
    if title:
        end = s.index(">") + 1
        s = s[:end] + f"<title>{escape(title)}</title>" + s[end:]
    empty = []
    for gid, extra in (groups or {}).items():
        tag = f'<g id={quoteattr(gid)}>'
        more = "".join(f" {k}={quoteattr(str(v))}" for k, v in extra.items())
        if tag in s:
            s = s.replace(tag, f'<g id={quoteattr(gid)}{more}>', 1)
        else:  # an artist with nothing to draw writes no group: an empty one says so
            empty.append(f'<g id={quoteattr(gid)}{more}/>')
    if empty:
        end = s.rindex("</svg>")
        s = s[:end] + "".join(empty) + s[end:]
    return s + "\n"


@styled
def save(fig, stem, formats=("png", "svg"), dpi=110, **svg_args):
    """The figure as STEM.png and STEM.svg (for scripts; the SVG as svg_text writes it, with
    svg_args: ident, title, groups, attrs). Returns the paths written."""
    written = []
    for ext in formats:
        path = f"{stem}.{ext}"
        if ext == "svg":
            with open(path, "w") as f:
                f.write(svg_text(fig, **svg_args))
        else:
            fig.savefig(path, dpi=dpi)
        written.append(path)
    return written


def _plain(v):
    """A tick value without exponent notation: 0.002, 0.5, 12, 2500."""
    if v == 0:
        return "0"
    return f"{v:.6g}" if 1e-4 <= abs(v) < 1e6 else f"{v:.3g}"


def _samples(v):
    if v >= 1000:
        return f"{v / 1000:g}k"
    return f"{v:g}"


def log_axis(ax, which, lo, hi, samples=False):
    """A log axis over [lo, hi] with round ticks: 1-2-5 per decade (1 per decade over wide
    spans, every integer multiple over less than a decade), plain numbers as labels, minor
    ticks unlabelled."""
    from matplotlib import ticker
    axis = ax.xaxis if which == "x" else ax.yaxis
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    decades = math.log10(hi / lo) if lo > 0 and hi > lo else 0.0
    subs = (1.0,) if decades > 4 else (1.0, 2.0, 5.0)
    loc = ticker.LogLocator(base=10, subs=subs, numticks=30)
    inside = [t for t in loc.tick_values(lo, hi) if lo <= t <= hi]
    if len(inside) < 2:
        loc = ticker.LogLocator(base=10, subs=(1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0),
                                numticks=60)
    axis.set_major_locator(loc)
    axis.set_major_formatter(ticker.FuncFormatter(
        lambda v, _: _samples(v) if samples else _plain(v)))
    axis.set_minor_formatter(ticker.NullFormatter())


def linear_axis(ax, which, lo, hi, nbins=6):
    """Round ticks (MaxNLocator) over [lo, hi] only: a band past hi (infinite values) gets
    no number ticks."""
    from matplotlib import ticker
    ticks = [t for t in ticker.MaxNLocator(nbins=nbins, steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi)
             if lo - 1e-12 * abs(hi - lo) <= t <= hi + 1e-12 * abs(hi - lo)]
    axis = ax.xaxis if which == "x" else ax.yaxis
    axis.set_major_locator(ticker.FixedLocator(ticks))
    axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: _plain(round(v, 12))))


def span(values, floor=0.0):
    """(lo, hi) of the finite values with a margin; a single value gets a span relative to
    it (a scaled scene draws the same). None when there is no finite value."""
    vs = [v for v in values if v is not None and math.isfinite(v)]
    if not vs:
        return None
    lo, hi = min(vs), max(vs)
    if hi <= lo:
        half = 0.5 * (abs(lo) or 1.0)
        lo, hi = lo - half, hi + half
    pad = 0.05 * (hi - lo)
    return lo - pad, hi + pad


def inf_band(ax, lo, hi, label, gid=None, frac=0.1):
    """A band above hi for infinite values: drawn, labelled on the y axis, and the y value
    where they sit returned (the axis then ends at the band's top)."""
    h = frac * (hi - lo)
    top = hi + 2 * h
    ax.axhspan(hi + 0.5 * h, top, color=INF_BAND, zorder=0, lw=0, gid=gid)
    ax.axhline(hi + 0.5 * h, color="#9ca3af", lw=0.6, ls=":", zorder=1)
    ax.annotate(label, xy=(0, hi + 1.25 * h), xycoords=("axes fraction", "data"),
                xytext=(-3, 0), textcoords="offset points", ha="right", va="center", fontsize=8)
    ax.set_ylim(lo, top)
    return hi + 1.25 * h
