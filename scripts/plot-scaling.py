#!/usr/bin/python3
"""The paper's Fig. 7 as a picture, from a scaling sweep: time by stage and peak memory
against s, and the escape energy per part against s, as it is and as a ratio to the largest s
(ebcs_render.charts.fig7_figure, the figure the sweep's report shows). Uses Debian's
python3-matplotlib (apt-get install python3-matplotlib); writes OUT/scaling.png and .svg.

Usage: /usr/bin/python3 scripts/plot-scaling.py OUT
"""
import os
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        sys.exit("plot-scaling: needs Debian's python3-matplotlib (run with /usr/bin/python3)")
    sys.path.insert(0, os.path.join(ROOT, "pipelines", "sweep"))
    sys.path.insert(0, os.path.join(ROOT, "pipelines", "render"))
    from ebcs_render import charts, figures
    from ebcs_sweep import scaling
    rows = scaling.build_table(out)
    if not rows:
        sys.exit(f"{out}: no cells in aggregate.csv")
    fig, groups = charts.fig7_figure(rows, scaling.stages_in(rows), scaling.build_part_table(out))
    written = figures.save(fig, os.path.join(out, "scaling"), ident="fig7", groups=groups)
    print("written: " + " and ".join(written))


if __name__ == "__main__":
    main()
