#!/usr/bin/python3
"""The paper's Fig. 7 as a picture, from a scaling sweep: time by stage against s, peak memory
against s, escape energy against s and its ratio to the largest s. Uses Debian's
python3-matplotlib (apt-get install python3-matplotlib); writes OUT/scaling.png and .svg.

Usage: /usr/bin/python3 scripts/plot-scaling.py OUT
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot-scaling: needs Debian's python3-matplotlib (run with /usr/bin/python3)")
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "pipelines", "sweep"))
    from ebcs_sweep import scaling as table
    rows = table.build_table(out)
    threads = sorted({r["threads"] for r in rows})
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    for th in threads:
        rs = [r for r in rows if r["threads"] == th]
        s = [r["samples"] for r in rs]
        for stage in table.stages_in(rows):
            ax[0].plot(s, [r[f"{stage}_s"] or 0 for r in rs], marker="o",
                       label=f"{stage} ({th} thr)")
        ax[1].plot(s, [r["peak_rss_mb"] or 0 for r in rs], marker="o", label=f"{th} thr")
        ax[2].errorbar(s, [r["ratio_to_largest_mean"] or 0 for r in rs],
                       yerr=[r["ratio_to_largest_sd"] or 0 for r in rs], marker="o", capsize=3,
                       label=f"{th} thr")
    ax[0].set(xscale="log", yscale="log", xlabel="samples s", ylabel="seconds", title="time by stage")
    ax[1].set(xscale="log", xlabel="samples s", ylabel="MB", title="peak memory of a stage job")
    ax[2].set(xscale="log", xlabel="samples s", ylabel="energy / energy at largest s",
              title="escape energy convergence")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"scaling.{ext}"), dpi=110)
    print(f"written: {os.path.join(out, 'scaling.png')} and .svg")


if __name__ == "__main__":
    main()
