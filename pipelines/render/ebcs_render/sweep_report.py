"""The report of a sweep, OUT/report.html, made to stay usable (and quick to write) at 10,000
cells.

The page opens with static summaries (no script needed): the counts, the best escape energy
over parts x grippers as a heat map (and per direction set where there are several), charts
(matplotlib SVG, charts.energy_chart) of the best escape energy against each swept gripper
parameter and against the direction where the sweep has such axes, and the failed cells (the
first FAILED_LISTED). The cell table follows: every row is embedded once as
JSON and a small inline script shows pages of PAGE_ROWS rows, sorted by any column and
filtered over all rows; without script the first page is there as plain HTML. Only the first
THUMBNAILS cells (config order) have their best cage drawn inline; every other row links to
its cell's best.svg and report.html. Writing it reads aggregate.csv, timings.csv and at most
THUMBNAILS pictures: the cell links follow the cell folder layout (Plan.cell_dir)."""
from __future__ import annotations

import csv
import json
import math
import os
import re

from .report import esc, num

PAGE_ROWS = 100       # rows per page of the cell table
THUMBNAILS = 50       # the first cells whose best cage is drawn inline
FAILED_LISTED = 100   # failed cells listed in the failures table

KEYS = ["part", "gripper", "direction_set", "samples", "seed", "threads"]
RESULT_COLUMNS = ["part", "gripper", "direction_set", "mode", "samples", "seed", "threads",
                  "best_escape_energy", "best_angle_deg", "cages", "reachable_cages"]
COLUMNS = RESULT_COLUMNS + ["time (s)", "status"]
TEXT_COLUMNS = {"part", "gripper", "direction_set", "mode", "status"}
LOG_RE = re.compile(r"\blog:\s*([^\s()]+)")

SWEEP_STYLE = """
.stats{display:flex;flex-wrap:wrap;gap:10px;margin:10px 0}
.stat{border:1px solid #d1d5db;border-radius:6px;padding:6px 14px;text-align:center;min-width:80px}
.stat b{display:block;font-size:22px}.stat.bad{border-color:#dc2626;color:#b91c1c}
table.heat td{min-width:70px;text-align:center}table.heat th{cursor:default}
table.heat td.none{color:#9ca3af}table.heat td.nocage{background:#f3f4f6;color:#4b5563}
table.heat td.failed,td.failed{color:#b91c1c}table.heat td.failed{background:#fee2e2}
table.heat small{display:block;font-size:11px}
.legend span{display:inline-block;padding:1px 8px;margin-right:4px;border:1px solid #d1d5db}
.pager{margin:4px 0}.pager button{margin-right:4px}.pager span{margin-left:8px}
nav a{margin-right:12px}
.pic.wide svg{max-width:100%;width:1050px}
"""

# The cell table: pages of D.page rows of the JSON data, sorted and filtered over every row.
# Sorting follows the page's other tables (report.PAGE_SCRIPT): numbers as numbers, 'inf'
# above every number, text after numbers, empty cells last either way; the filter keeps the
# rows whose text holds every word typed.
SWEEP_SCRIPT = """
(function(){
var el=document.getElementById('cells-data');if(!el)return;
var D=JSON.parse(el.textContent),rows=D.rows,N=rows.length,NC=D.columns.length;
var table=document.getElementById('cells'),body=table.tBodies[0],ths=table.tHead.rows[0].cells;
var thumbs={};
Array.prototype.forEach.call(body.querySelectorAll('tr[data-i]'),function(tr){
 var s=tr.querySelector('td.thumb svg');if(s)thumbs[tr.getAttribute('data-i')]=s;});
var hay=rows.map(function(r){return r.slice(0,NC).join(' ').toLowerCase();});
function key(t){if(t===''||t==='none')return[2,0];if(t==='inf')return[0,Infinity];
 var n=parseFloat(t);return isNaN(n)?[1,t.toLowerCase()]:[0,n];}
function cmp(a,b){if(a[0]!==b[0])return a[0]-b[0];return a[1]<b[1]?-1:a[1]>b[1]?1:0;}
var keys={};
function colKeys(c){if(!keys[c])keys[c]=rows.map(function(r){return key(r[c]);});return keys[c];}
var order=[],sortCol=-1,asc=true,pageNo=0;
var filter=document.getElementById('cells-filter'),pager=document.getElementById('cells-pager');
function apply(){var terms=filter.value.toLowerCase().split(/\\s+/).filter(Boolean);order=[];
 for(var i=0;i<N;i++){var h=hay[i],ok=true;
  for(var j=0;j<terms.length;j++)if(h.indexOf(terms[j])<0){ok=false;break;}
  if(ok)order.push(i);}
 if(sortCol>=0){var k=colKeys(sortCol);order.sort(function(x,y){var a=k[x],b=k[y];
  if((a[0]===2)!==(b[0]===2))return a[0]===2?1:-1;var c=cmp(a,b);return(asc?c:-c)||x-y;});}}
function link(td,href,label){var a=document.createElement('a');a.href=href;a.textContent=label;
 td.appendChild(a);td.appendChild(document.createTextNode(' '));}
function cellDir(r){var k=D.keys;return 'cells/'+r[k[0]]+'/'+r[k[1]]+'/'+r[k[2]]+'/s'+r[k[3]]+
 '-seed'+r[k[4]]+'-t'+r[k[5]];}
function row(i){var r=rows[i],tr=document.createElement('tr'),td;tr.setAttribute('data-i',i);
 var ok=r[D.status]==='ok';
 for(var c=0;c<NC;c++){td=document.createElement('td');
  td.className=(D.text[c]?'text':'')+(c===D.status&&!ok?' failed':'');
  td.textContent=r[c];tr.appendChild(td);}
 td=document.createElement('td');td.className='text thumb';
 if(thumbs[i]){td.appendChild(thumbs[i]);td.appendChild(document.createElement('br'));}
 var d=cellDir(r);
 if(ok&&D.links){if(r[D.energy]!=='')link(td,d+'/best.svg','picture');link(td,d+'/report.html','report');}
 if(r[NC])link(td,r[NC],'log');
 tr.appendChild(td);return tr;}
var bFirst,bPrev,bNext,bLast,info;
function button(id,label,f){var b=document.createElement('button');b.type='button';b.id=id;
 b.textContent=label;b.addEventListener('click',function(){f();show();});pager.appendChild(b);return b;}
function pages(){return Math.max(1,Math.ceil(order.length/D.page));}
function show(){var n=pages();pageNo=Math.max(0,Math.min(pageNo,n-1));
 var s=pageNo*D.page,e=Math.min(order.length,s+D.page),f=document.createDocumentFragment();
 for(var j=s;j<e;j++)f.appendChild(row(order[j]));
 while(body.firstChild)body.removeChild(body.firstChild);body.appendChild(f);
 info.textContent=order.length?('rows '+(s+1)+'\\u2013'+e+' of '+order.length+
  (order.length<N?' matching (of '+N+' cells)':' cells')+', page '+(pageNo+1)+' of '+n):
  'no cell matches';
 bFirst.disabled=bPrev.disabled=pageNo===0;bNext.disabled=bLast.disabled=pageNo>=n-1;}
pager.textContent='';
bFirst=button('cells-first','\\u00ab first',function(){pageNo=0;});
bPrev=button('cells-prev','\\u2039 previous',function(){pageNo--;});
bNext=button('cells-next','next \\u203a',function(){pageNo++;});
bLast=button('cells-last','last \\u00bb',function(){pageNo=pages()-1;});
info=document.createElement('span');info.id='cells-info';pager.appendChild(info);
Array.prototype.forEach.call(ths,function(th,c){if(c>=NC)return;
 th.addEventListener('click',function(){asc=sortCol===c?!asc:true;sortCol=c;
  Array.prototype.forEach.call(ths,function(h){h.classList.remove('sorted-asc','sorted-desc');});
  th.classList.add(asc?'sorted-asc':'sorted-desc');pageNo=0;apply();show();});});
filter.addEventListener('input',function(){pageNo=0;apply();show();});
apply();show();
})();
"""

# Heat map colours, low to high escape energy (viridis, its palest end first); a complete
# cage is darker than any number.
HEAT_STOPS = [(0xfd, 0xe7, 0x25), (0x5e, 0xc9, 0x62), (0x21, 0x91, 0x8c), (0x3b, 0x52, 0x8b)]
COMPLETE = (0x44, 0x01, 0x54)


def cell_dir(r):
    return (f"cells/{r['part']}/{r['gripper']}/{r['direction_set']}/"
            f"s{r['samples']}-seed{r['seed']}-t{r['threads']}")


def is_ok(r):
    return (r.get("status") or "ok").strip() == "ok"


def energy(text):
    """A best_escape_energy of the CSV as a number (inf for a complete cage); None if empty."""
    if text in ("", None):
        return None
    try:
        return float(text)
    except ValueError:
        return None


def log_of(status):
    m = LOG_RE.search(status or "")
    return m.group(1) if m else ""


def hex_colour(rgb):
    return "#%02x%02x%02x" % rgb


def heat_colour(v, lo, hi):
    """Background and text colours for energy v on the scale [lo, hi]."""
    if math.isinf(v):
        rgb = COMPLETE
    else:
        t = 1.0 if hi <= lo else min(1.0, max(0.0, (v - lo) / (hi - lo)))
        x = t * (len(HEAT_STOPS) - 1)
        i = min(int(x), len(HEAT_STOPS) - 2)
        f = x - i
        a, b = HEAT_STOPS[i], HEAT_STOPS[i + 1]
        rgb = tuple(round(a[k] + (b[k] - a[k]) * f) for k in range(3))
    lum = (0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2]) / 255
    return hex_colour(rgb), ("#111" if lum > 0.55 else "#fff")


def energy_label(v):
    return "complete cage" if math.isinf(v) else f"{v:.4g}"


class Group:
    """The cells of one heat map entry: counts and the best escape energy (and where)."""
    __slots__ = ("cells", "failed", "best", "where")

    def __init__(self):
        self.cells = self.failed = 0
        self.best = None
        self.where = None

    def add(self, r, ok, e):
        self.cells += 1
        if not ok:
            self.failed += 1
        elif e is not None and (self.best is None or e > self.best):
            self.best, self.where = e, r


def heat_td(g, scale):
    if g is None or g.cells == 0:
        return '<td class="none" title="no cell">\u2013</td>'
    title = f"{g.cells} cells, {g.failed} failed"
    more = f"<small>{g.failed} failed</small>" if g.failed and g.failed < g.cells else ""
    if g.best is None:
        if g.failed == g.cells:
            return f'<td class="failed" title="{esc(title)}">failed</td>'
        return f'<td class="nocage" title="{esc(title)}">no cage{more}</td>'
    w = g.where
    title += (f"; best: {w['direction_set']}, s{w['samples']}-seed{w['seed']}-t{w['threads']}")
    bg, fg = heat_colour(g.best, *scale)
    return (f'<td style="background:{bg};color:{fg}" data-energy="{esc(w["best_escape_energy"])}" '
            f'title="{esc(title)}">{esc(energy_label(g.best))}{more}</td>')


def heat_table(ident, corner, row_keys, col_keys, groups, totals, scale, lead=None):
    """rows x columns of best energies, and a last column over all columns of the row.
    lead: optional (headers, {row key: [cells]}) of plain columns before the map."""
    lead_h, lead_v = lead or ([], {})
    head = (f'<th class="text">{esc(corner)}</th>' + "".join(f"<th>{esc(h)}</th>" for h in lead_h)
            + "".join(f"<th>{esc(c)}</th>" for c in col_keys) + "<th>all</th>")
    body = []
    for rk in row_keys:
        tds = "".join(f"<td>{esc(v)}</td>" for v in lead_v.get(rk, []))
        tds += "".join(heat_td(groups.get((rk, ck)), scale) for ck in col_keys)
        body.append(f'<tr><th class="text">{esc(rk)}</th>{tds}{heat_td(totals.get(rk), scale)}</tr>')
    return (f'<table class="heat" id="{ident}"><thead><tr>{head}</tr></thead>'
            f"<tbody>{''.join(body)}</tbody></table>")


def legend(scale):
    lo, hi = scale
    if lo is None:
        steps = []
    elif hi <= lo:
        steps = [lo]
    else:
        steps = [lo + (hi - lo) * k / 4 for k in range(5)]
    parts = []
    for v in steps:
        bg, fg = heat_colour(v, lo, hi)
        parts.append(f'<span style="background:{bg};color:{fg}">{v:.4g}</span>')
    bg, fg = heat_colour(math.inf, 0, 1)
    parts.append(f'<span style="background:{bg};color:{fg}">complete cage</span>')
    parts.append('<span style="background:#f3f4f6">no cage</span>')
    parts.append('<span style="background:#fee2e2;color:#b91c1c">failed</span>')
    return ('<p class="legend">Best escape energy (the highest over the cells; higher is a '
            f'stronger cage): {"".join(parts)}</p>')


def unique(values):
    return list(dict.fromkeys(values))


def read_times(out_dir):
    times = {}
    tpath = os.path.join(out_dir, "timings.csv")
    if os.path.exists(tpath):
        with open(tpath) as f:
            for t in csv.DictReader(f):
                k = (t["part"], t["gripper"], t["samples"], t["seed"], t["threads"])
                try:
                    times[k] = times.get(k, 0.0) + float(t["seconds"] or 0)
                except ValueError:
                    pass
    return times


def json_script(ident, obj):
    """obj as JSON inside <script type="application/json">: '<', '>' and '&' as \\u escapes,
    so no text in it can close the element."""
    text = json.dumps(obj, separators=(",", ":"), ensure_ascii=False)
    text = text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    return f'<script type="application/json" id="{ident}">{text}</script>'


def duration(s):
    s = int(round(s))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


# The summary charts: at most this many series (lines) in one chart; past it, coarser series.
MAX_SERIES = 10
# ebcs-gripper's numeric parameters: ebcs_sweep.plan.GENERATOR_PARAMS less the text ones
# (centers), kept here so that the report reads a sweep folder without the sweep package
# (tests/render/test_sweep_report.py checks that the two agree).
GRIPPER_PARAMS = ("jaw_width", "jaw_height", "opening", "radius", "ring", "ring_radius", "phase",
                  "segments")
NUMBER = r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?"


def gripper_parameters(name, keys):
    """The generator parameters a generated gripper's name carries (ebcs_sweep.plan names a
    generated gripper <generator or name>-<key><value>-...): {key: value}."""
    out = {}
    for k in keys:
        m = re.search(rf"(?:^|-){re.escape(k)}({NUMBER})(?=-|$)", name)
        if m:
            out[k] = float(m.group(1))
    return out


def pick_series(rows, choices):
    """The first of choices (tuples of row keys) that splits rows into at most MAX_SERIES
    series: (key, labels in first-seen order); (None, ["all cells"]) when none does."""
    for keys in choices:
        labels = unique(" / ".join(r[k] for k in keys) for r in rows)
        if len(labels) <= MAX_SERIES:
            return keys, labels
    return None, ["all cells"]


def best_points(items, keys):
    """items: (row, x, energy). Per series and x: (x, best energy, lowest and highest finite
    energy): [(label, [(x, best, lo, hi), ...])]."""
    labels = unique(" / ".join(r[k] for k in keys) if keys else "all cells" for r, _, _ in items)
    at = {}
    for r, x, e in items:
        label = " / ".join(r[k] for k in keys) if keys else "all cells"
        at.setdefault((label, x), []).append(e)
    out = []
    for label in labels:
        pts = []
        for (lab, x), es in at.items():
            if lab != label:
                continue
            fin = [e for e in es if math.isfinite(e)]
            pts.append((x, max(es), min(fin) if fin else None, max(fin) if fin else None))
        out.append((label, sorted(pts)))
    return out


def read_direction_energies(out_dir, rows, oks):
    """(row, angle, energy) of every ok cell and direction with a cage: each direction's best
    cage from cages.csv where the sweep has one, else each cell's best cage and its direction."""
    by_cell = {tuple(r[k] for k in KEYS): r for r, ok in zip(rows, oks) if ok}
    path = os.path.join(out_dir, "cages.csv")
    best = {}
    if os.path.exists(path):
        with open(path) as f:
            for c in csv.DictReader(f):
                r = by_cell.get(tuple(c.get(k, "") for k in KEYS))
                e = energy(c.get("escape_energy"))
                if r is None or e is None or c.get("angle_deg") in ("", None):
                    continue
                k = (id(r), float(c["angle_deg"]))
                if k not in best or e > best[k][2]:
                    best[k] = (r, k[1], e)
        if best:
            return list(best.values())
    out = []
    for r in by_cell.values():
        e = energy(r.get("best_escape_energy"))
        if e is not None and r.get("best_angle_deg") not in ("", None):
            out.append((r, float(r["best_angle_deg"]), e))
    return out


def summary_charts(out_dir, rows, oks, energies):
    """The best escape energy against each swept gripper parameter (one with two or more
    values over the sweep's generated grippers) and against the direction (per mode, where
    the sweep has two or more directions of it): [(heading, svg)]."""
    charts = []
    from . import charts as ch  # matplotlib only when a chart is drawn
    keys = GRIPPER_PARAMS
    params = {g: gripper_parameters(g, keys) for g in unique(r["gripper"] for r in rows)}
    for k in keys:
        values = {p[k] for p in params.values() if k in p}
        if len(values) < 2:
            continue
        items = [(r, params[r["gripper"]][k], e) for r, ok, e in zip(rows, oks, energies)
                 if ok and e is not None and k in params[r["gripper"]]]
        if not items:
            continue
        series_keys, _ = pick_series([r for r, _, _ in items], [("part",)])
        svg = ch.energy_chart(
            best_points(items, series_keys), f"energy-vs-{k}",
            f"best escape energy against the gripper's {k}", k,
            ylabel="best escape energy (bars: range)")
        if svg:
            charts.append((f"against the gripper's {k}", svg))
    modes = {}
    for item in read_direction_energies(out_dir, rows, oks):
        modes.setdefault(item[0].get("mode") or "gravity", []).append(item)
    for mode, items in modes.items():
        if len({x for _, x, _ in items}) < 2:
            continue
        series_keys, _ = pick_series([r for r, _, _ in items],
                                     [("part", "gripper"), ("gripper",), ("part",)])
        what = "push direction" if mode == "push" else f"{mode} direction"
        svg = ch.energy_chart(best_points(items, series_keys), f"energy-vs-{mode}-direction",
                              f"best escape energy against the {what}", f"{what} (deg)",
                              ylabel="best escape energy (bars: range)")
        if svg:
            charts.append((f"against the {what}", svg))
    return charts


def sweep_body(out_dir, name, rows):
    """The page's body (without the scaling section) and the number of thumbnails inlined."""
    times = read_times(out_dir)
    n = len(rows)
    oks = [is_ok(r) for r in rows]
    energies = [energy(r.get("best_escape_energy", "")) if ok else None
                for r, ok in zip(rows, oks)]
    failed = [i for i in range(n) if not oks[i]]
    with_cage = sum(1 for e in energies if e is not None)
    complete = sum(1 for e in energies if e is not None and math.isinf(e))

    parts = unique(r["part"] for r in rows)
    grippers = unique(r["gripper"] for r in rows)
    sets = unique(r["direction_set"] for r in rows)
    pair, pair_all, per_set, set_all = {}, {}, {}, {}
    set_mode = {}
    for r, ok, e in zip(rows, oks, energies):
        p, g, s = r["part"], r["gripper"], r["direction_set"]
        for d, k in ((pair, (p, g)), (pair_all, p), (per_set, (s, g)), (set_all, s)):
            grp = d.get(k)
            if grp is None:
                grp = d[k] = Group()
            grp.add(r, ok, e)
        set_mode.setdefault(s, r.get("mode", ""))
    shown = [grp.best for d in (pair, per_set) for grp in d.values()
             if grp.best is not None and math.isfinite(grp.best)]
    scale = (min(shown), max(shown)) if shown else (None, None)

    # The thumbnails and whether the cells were drawn (their report.html exists): looked at
    # for the first THUMBNAILS cells only, the rest follow the folder layout.
    thumbs, drawn = {}, None
    for i in range(min(n, THUMBNAILS)):
        if not oks[i]:
            continue
        d = os.path.join(out_dir, cell_dir(rows[i]))
        if not drawn:
            drawn = os.path.exists(os.path.join(d, "report.html"))
        if energies[i] is not None:
            pic = os.path.join(d, "best.svg")
            if os.path.exists(pic):
                with open(pic) as f:
                    thumbs[i] = f.read()
    if drawn is None:  # none of the first cells is ok: ask the first ok cell
        first = next((i for i in range(n) if oks[i]), None)
        drawn = first is not None and os.path.exists(
            os.path.join(out_dir, cell_dir(rows[first]), "report.html"))

    # Every row as the table shows it, and the log of a failed cell.
    data = []
    for r, ok in zip(rows, oks):
        t = times.get((r["part"], r["gripper"], r["samples"], r["seed"], r["threads"]))
        status = (r.get("status") or "ok").strip() or "ok"
        data.append([r.get(c, "") or "" for c in RESULT_COLUMNS] +
                    [num(t, 4) if t is not None else "", status, "" if ok else log_of(status)])

    # Counts.
    def stat(label, value, ident, bad=False, href=None):
        inner = f"<b>{value}</b>{esc(label)}"
        if href:
            inner = f'<a href="{href}" style="color:inherit">{inner}</a>'
        return f'<div class="stat{" bad" if bad else ""}" data-count="{ident}">{inner}</div>'
    stats = ('<div class="stats" id="counts">' + stat("cells", n, "cells") +
             stat("ok", n - len(failed), "ok") +
             stat("failed", len(failed), "failed", bad=bool(failed),
                  href="#failed" if failed else None) +
             stat("with a cage", with_cage, "with-cage") +
             stat("complete cages", complete, "complete") +
             stat("no cage", n - len(failed) - with_cage, "no-cage") + "</div>")
    samples = unique(r["samples"] for r in rows)
    seeds = unique(r["seed"] for r in rows)
    threads = unique(r["threads"] for r in rows)
    total_s = sum(times.values())
    grid = (f"{len(parts)} parts x {len(grippers)} grippers x {len(sets)} direction sets; "
            f"samples {', '.join(samples)}; {len(seeds)} seed{'s' if len(seeds) != 1 else ''}; "
            f"threads {', '.join(threads)}.")
    if total_s:
        grid += f" The jobs took {duration(total_s)} in all."

    sections = []
    if parts and grippers:
        sections.append(
            '<h2 id="best">Best escape energy: parts x grippers</h2>' + legend(scale) +
            heat_table("heatmap", "part \\ gripper", parts, grippers, pair, pair_all, scale))
    if len(sets) > 1:
        lead = (["mode", "cells", "failed"],
                {s: [set_mode[s], set_all[s].cells, set_all[s].failed] for s in sets})
        sections.append(
            '<h2 id="best-by-set">Best escape energy per direction set</h2>' +
            heat_table("by-set", "direction set \\ gripper", sets, grippers, per_set, set_all,
                       scale, lead))

    charts = summary_charts(out_dir, rows, oks, energies)
    if charts:
        sections.append(
            '<h2 id="charts">Best escape energy against the gripper parameters and the '
            'directions</h2><p>Each point is the best escape energy over the cells at that '
            "value (a triangle in the top band: a complete cage), its bar the range of those "
            "cells' finite energies.</p><div class=\"pics\">" +
            "".join(f'<div class="pic" data-kind="summary-chart" title="{esc(h)}">{svg}</div>'
                    for h, svg in charts) + "</div>")

    if failed:
        listed = failed[:FAILED_LISTED]
        frows = []
        for i in listed:
            log = data[i][len(COLUMNS)]
            frows.append(
                "<tr>" + "".join(f'<td class="{"text" if c in TEXT_COLUMNS else ""}">'
                                 f"{esc(rows[i][c])}</td>" for c in KEYS) +
                f'<td class="text failed">{esc(data[i][len(COLUMNS) - 1])}</td><td class="text">'
                + (f'<a href="{esc(log)}">log</a>' if log else "") + "</td></tr>")
        note = (f"The first {len(listed)} of {len(failed)} failed cells (config order); "
                f"{len(failed) - len(listed)} more: type <i>failed</i> in the cell table's "
                "filter, or see aggregate.csv's status column."
                if len(failed) > len(listed) else
                "In config order; each links to its log.")
        sections.append(
            f'<h2 id="failed">Failed cells ({len(failed)})</h2><p>{note}</p>'
            '<table class="sortable" id="failures"><thead><tr>' +
            "".join(f'<th class="{"text" if c in TEXT_COLUMNS else ""}">{esc(c)}</th>' for c in KEYS)
            + '<th class="text">status</th><th class="text">log</th></tr></thead>'
            f"<tbody>{''.join(frows)}</tbody></table>")

    # The cell table: the first page as HTML (what shows without script), every row as JSON.
    def static_row(i):
        r = data[i]
        ok = oks[i]
        tds = "".join(
            f'<td class="{"text" if c in TEXT_COLUMNS else ""}'
            f'{" failed" if c == "status" and not ok else ""}">{esc(v)}</td>'
            for c, v in zip(COLUMNS, r))
        d = cell_dir(rows[i])
        links = []
        if ok and drawn:
            if energies[i] is not None:
                links.append(f'<a href="{esc(d)}/best.svg">picture</a>')
            links.append(f'<a href="{esc(d)}/report.html">report</a>')
        if r[len(COLUMNS)]:
            links.append(f'<a href="{esc(r[len(COLUMNS)])}">log</a>')
        pic = f"{thumbs[i]}<br>" if i in thumbs else ""
        return f'<tr data-i="{i}">{tds}<td class="text thumb">{pic}{" ".join(links)}</td></tr>'

    head = "".join(f'<th class="{"text" if c in TEXT_COLUMNS else ""}">{esc(c)}</th>'
                   for c in COLUMNS) + '<th class="text">best cage</th>'
    first = min(n, PAGE_ROWS)
    meta = {"columns": COLUMNS, "text": [c in TEXT_COLUMNS for c in COLUMNS],
            "keys": [COLUMNS.index(k) for k in KEYS],
            "energy": COLUMNS.index("best_escape_energy"), "status": COLUMNS.index("status"),
            "page": PAGE_ROWS, "links": bool(drawn), "rows": data}
    table = (
        f'<h2 id="cell-table">Cells ({n})</h2>'
        f"<p>{PAGE_ROWS} rows a page. Click a column to sort, type to filter (every word must "
        "match); both apply to all rows. The first "
        f"{min(n, THUMBNAILS)} cells (config order) show their best cage; every cell links to "
        "its picture and report. Energies are certified lower bounds; time is the sum of the "
        "jobs of the cell's run (its run job, or its stage jobs; the shared work is counted for "
        "each of its direction sets).</p>"
        '<input class="cell-filter" id="cells-filter" placeholder="filter rows (all pages)" '
        'style="margin:4px 0 8px 0;padding:3px;width:320px">'
        f'<div class="pager" id="cells-pager"><noscript>The first {first} of {n} cells; '
        "paging, sorting and filtering need JavaScript (aggregate.csv has every row)."
        "</noscript></div>"
        f'<table class="paged" id="cells"><thead><tr>{head}</tr></thead>'
        f"<tbody>{''.join(static_row(i) for i in range(first))}</tbody></table>"
        + json_script("cells-data", meta) + f"<script>{SWEEP_SCRIPT}</script>")

    nav = ('<nav><a href="#best">best energies</a>' +
           ('<a href="#best-by-set">per direction set</a>' if len(sets) > 1 else "") +
           ('<a href="#charts">charts</a>' if charts else "") +
           (f'<a href="#failed">failed cells ({len(failed)})</a>' if failed else "") +
           '<a href="#cell-table">all cells</a>' +
           ('<a href="#scaling">scaling</a>' if len(set(samples)) > 1 else "") + "</nav>")
    head_text = (f"{n} cells: {n - len(failed)} ok, "
                 + (f'<a href="#failed">{len(failed)} failed</a>' if failed else "none failed")
                 + ".")
    body = (f"<h1>ebcs sweep: {esc(name)}</h1><p>{head_text} {esc(grid)}</p>{stats}{nav}"
            + "".join(sections) + table)
    return body, len(thumbs)
