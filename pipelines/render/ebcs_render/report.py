"""Pictures and report.html of a run folder, and the report of a sweep. Pages are
self-contained: SVG inline, style and script inline, no network resource of any kind."""
from __future__ import annotations

import csv
import html
import json
import math
import os

from .pictures import cage_svg, diagram_svg, slice_svg
from .run import Run, energy_text

PAGE_STYLE = """
body{font:14px/1.4 sans-serif;margin:24px;color:#111;max-width:1400px}
h1{font-size:22px}h2{font-size:18px;margin-top:28px}h3{font-size:15px}
table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #d1d5db;padding:3px 8px;text-align:right}
th{background:#f3f4f6;cursor:pointer;user-select:none}th.sorted-asc::after{content:" \\25b2"}
th.sorted-desc::after{content:" \\25bc"}td.text,th.text{text-align:left}
.pics{display:flex;flex-wrap:wrap;gap:12px}.pic{border:1px solid #e5e7eb;padding:4px}
.pic svg{max-width:520px;height:auto}.thumb svg{width:180px;height:auto}
input.filter{margin:4px 0 8px 0;padding:3px;width:320px}
"""

# Sorting and filtering of every table with class "sortable": click a header to sort by that
# column (numbers as numbers, empty cells last either way), type in the filter box to keep
# matching rows.
PAGE_SCRIPT = """
(function(){
function key(td){var t=td.getAttribute('data-sort')||td.textContent.trim();
 if(t===''||t==='none')return[2,0];if(t==='inf')return[0,Infinity];var n=parseFloat(t);
 return isNaN(n)?[1,t.toLowerCase()]:[0,n];}
function cmp(a,b){if(a[0]!==b[0])return a[0]-b[0];return a[1]<b[1]?-1:a[1]>b[1]?1:0;}
document.querySelectorAll('table.sortable').forEach(function(tb){
 tb.querySelectorAll('th').forEach(function(th,i){th.addEventListener('click',function(){
  var asc=!th.classList.contains('sorted-asc');
  tb.querySelectorAll('th').forEach(function(h){h.classList.remove('sorted-asc','sorted-desc');});
  th.classList.add(asc?'sorted-asc':'sorted-desc');
  var body=tb.tBodies[0];var rows=Array.prototype.slice.call(body.rows);
  rows.sort(function(r1,r2){var a=key(r1.cells[i]),b=key(r2.cells[i]);
   if((a[0]===2)!==(b[0]===2))return a[0]===2?1:-1;var c=cmp(a,b);return asc?c:-c;});
  rows.forEach(function(r){body.appendChild(r);});});});});
document.querySelectorAll('input.filter').forEach(function(inp){
 var tb=document.getElementById(inp.getAttribute('data-table'));
 inp.addEventListener('input',function(){var q=inp.value.toLowerCase();
  Array.prototype.forEach.call(tb.tBodies[0].rows,function(r){
   r.style.display=r.textContent.toLowerCase().indexOf(q)>=0?'':'none';});});});
})();
"""


def esc(v):
    return html.escape(str(v))


def num(v, digits=5):
    if v is None:
        return ""
    if v == "inf" or (isinstance(v, float) and math.isinf(v)):
        return "inf"
    try:
        return f"{float(v):.{digits}g}"
    except (TypeError, ValueError):
        return str(v)


def page(title, body, style=""):
    """A self-contained page: PAGE_STYLE (and style) in its head, PAGE_SCRIPT after body."""
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{esc(title)}</title><style>{PAGE_STYLE}{style}</style></head><body>"
            f"{body}<script>{PAGE_SCRIPT}</script></body></html>\n")


def write(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def render_run(folder, top=3, slices=True, timings=True, out=None):
    """Writes the pictures into <folder>/render/ and <folder>/report.html; returns the list of
    pictures written (relative to folder)."""
    run = Run(folder)
    out = out or folder
    pic_dir = os.path.join(out, "render")
    os.makedirs(pic_dir, exist_ok=True)
    written = []
    u_t = run.params.get("u_t")  # summary.json always records it (no made-up fallback)
    sections = []
    slices = slices and run.has_complex()
    for d in run.directions:
        k = d.rank
        cages = d.cages[:top] if top >= 0 else d.cages
        pics = []
        rows_h5 = d.cage_rows() if slices else []
        for i, c in enumerate(cages, start=1):
            svg = cage_svg(run, d, c, i)
            name = f"render/cage-r{k}-{i}.svg"
            write(os.path.join(out, name), svg)
            written.append(name)
            item = f'<div class="pic" data-kind="cage">{svg}</div>'
            if slices:
                ssvg = slice_svg(run, d, c, i, cage_row=rows_h5[i - 1])
                sname = f"render/slice-r{k}-{i}.svg"
                write(os.path.join(out, sname), ssvg)
                written.append(sname)
                item += f'<div class="pic" data-kind="slice">{ssvg}</div>'
            pics.append(item)
        dsvg, counts, zero = diagram_svg(d, u_t)
        dname = f"render/diagram-r{k}.svg"
        write(os.path.join(out, dname), dsvg)
        written.append(dname)
        rows = "".join(
            f"<tr><td>{i}</td><td>{num(c['escape_energy'])}</td><td>{num(c['paper_energy'])}</td>"
            f"<td>{num(c['x'])}</td><td>{num(c['y'])}</td><td>{num(c['theta_deg'])}</td>"
            f"<td>{num(c['potential'])}</td><td>{c['void_tetrahedra']}</td>"
            f"<td class=\"text\">{'yes' if c['reachable'] else 'no'}</td></tr>"
            for i, c in enumerate(d.cages, start=1))
        best = energy_text(d.best["escape_energy"]) if d.best else "no reachable cage"
        sections.append(
            f'<h2 id="direction-{k}">Direction {d.angle_deg:g}\u00b0 (rank {k}): {esc(best)}</h2>'
            f'<div class="pics">{"".join(pics)}<div class="pic" data-kind="diagram">{dsvg}</div></div>'
            f'<h3>All {len(d.cages)} listed cages</h3>'
            f'<table class="sortable" id="cages-{k}"><thead><tr><th>#</th><th>escape energy</th>'
            f'<th>paper energy</th><th>x</th><th>y</th><th>theta (deg)</th><th>potential</th>'
            f'<th>void tetrahedra</th><th class="text">reachable</th></tr></thead>'
            f'<tbody>{rows}</tbody></table>')
    s = run.summary
    params = "".join(f"<tr><td class=\"text\">{esc(k)}</td><td class=\"text\">{esc(v)}</td></tr>"
                     for k, v in s["parameters"].items())
    cx = "".join(f"<tr><td class=\"text\">{esc(k)}</td><td>{esc(v)}</td></tr>"
                 for k, v in s.get("complex", {}).items())
    ranked = "".join(
        f"<tr><td>{d.rank}</td><td>{d.angle_deg:g}</td>"
        f"<td>{num(d.best['escape_energy']) if d.best else ''}</td><td>{len(d.cages)}</td>"
        f"<td>{sum(1 for c in d.cages if c['reachable'])}</td>"
        f"<td class=\"text\"><a href=\"#direction-{d.rank}\">pictures</a></td></tr>"
        for d in sorted(run.directions, key=lambda d: d.rank))
    tim = ""
    if timings and s.get("timings_s"):
        tim = ("<h2>Timings (s)</h2><table><tbody>" + "".join(
            f"<tr><td class=\"text\">{esc(k)}</td><td>{num(v, 4)}</td></tr>"
            for k, v in s["timings_s"].items()) + "</tbody></table>")
    best = s.get("best")
    headline = (f"best: {energy_text(best['escape_energy'])} at direction {best['angle_deg']:g}\u00b0"
                if best else "no reachable cage")
    body = (f"<h1>ebcs run: {esc(os.path.basename(str(s['parameters'].get('part', ''))))} in "
            f"{esc(os.path.basename(str(s['parameters'].get('gripper', ''))))}</h1>"
            f"<p>{esc(s.get('tool', 'ebcs'))} {esc(s.get('version', ''))}, mode {esc(run.mode)}; "
            f"{esc(headline)}. Every energy is a certified lower bound; a pose is drawn as its "
            "part placed by R(theta) p + (x, y).</p>"
            f'<h2>Ranked directions</h2><table class="sortable" id="directions"><thead><tr>'
            f"<th>rank</th><th>angle (deg)</th><th>best escape energy</th><th>cages</th>"
            f"<th>reachable</th><th class=\"text\"></th></tr></thead><tbody>{ranked}</tbody></table>"
            + "".join(sections) +
            f"<h2>Parameters</h2><table><tbody>{params}</tbody></table>"
            f"<h2>Complex</h2><table><tbody>{cx}</tbody></table>{tim}")
    write(os.path.join(out, "report.html"), page("ebcs report", body))
    return written


def render_sweep(out_dir):
    """OUT/report.html: the counts, the best escape energies (parts x grippers, and per
    direction set), the failed cells, and every cell in a paged table (sortable and
    filterable over all rows) that links to the cell's picture and report; the first cells
    show their best cage inline (ebcs_render.sweep_report)."""
    from .sweep_report import SWEEP_STYLE, sweep_body
    with open(os.path.join(out_dir, "aggregate.csv")) as f:
        rows = list(csv.DictReader(f))
    name = os.path.basename(os.path.abspath(out_dir))
    body, _ = sweep_body(out_dir, name, rows)
    if len({r["samples"] for r in rows}) > 1:
        # A scaling study: the paper's Fig. 7 from the sweep's own table.
        import sys
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
            os.path.abspath(__file__)))), "sweep"))
        from ebcs_sweep.scaling import build_part_table, build_table, stages_in
        from .charts import scaling_charts
        rows = build_table(out_dir)
        charts = scaling_charts(rows, stages_in(rows), build_part_table(out_dir))
        body += ('<h2 id="scaling">Scaling (the paper\'s Fig. 7)</h2><p>Time and peak memory '
                 "over the parts and seeds; the escape energy per part, over its seeds "
                 "(scripts/plot-scaling.py draws the same figure as scaling.png and .svg)."
                 '</p><div class="pics">' +
                 "".join(f'<div class="pic wide" data-kind="fig7">{c}</div>'
                         for c in charts if c) + "</div>")
    write(os.path.join(out_dir, "report.html"), page(f"ebcs sweep {name}", body, SWEEP_STYLE))


def render_cell(folder, best_out, top=1):
    """A sweep cell: its best cage as best.svg and a light report (no slices, no timings, so
    the cell's files stay byte-identical between runs)."""
    written = render_run(folder, top=top, slices=False, timings=False)
    run = Run(folder)
    best = run.summary.get("best")
    if best:
        d = next(d for d in run.directions if float(d.angle_deg) == float(best["angle_deg"]))
        write(best_out, cage_svg(run, d, best, 1))
    return written


def main_json(path):
    with open(path) as f:
        return json.load(f)
