"""A result in a notebook and at the prompt: its best cage as an SVG picture, plot() on a
matplotlib axis, verify's upper bounds, progress bars, warnings, docstrings and type stubs."""
import os
import warnings
import xml.etree.ElementTree as ET

import pytest

import ebcs
from conftest import GRIPPER, PART

ARTEFACTS = os.environ.get("EBCS_ARTEFACTS")


def test_a_result_shows_its_best_cage_as_svg(small_run):
    svg = small_run._repr_svg_()
    root = ET.fromstring(svg)
    assert root.tag.endswith("svg")
    ids = {e.get("id") for e in root.iter()}
    assert {"gripper", "part", "force-arrow"} <= {i.split("_")[0] for i in ids if i}
    assert f"{small_run.best.escape_energy:.4g}" in svg
    if ARTEFACTS:
        os.makedirs(ARTEFACTS, exist_ok=True)
        with open(os.path.join(ARTEFACTS, "python-best-cage.svg"), "w") as f:
            f.write(svg)


def test_plot_draws_on_an_axis(small_run):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    assert small_run.plot(ax=ax) is ax
    gids = [p.get_gid() for p in ax.patches]
    assert gids.count("gripper") == len(small_run.gripper.polygons)
    assert gids.count("part") == len(small_run.part.polygons)
    if ARTEFACTS:
        fig.savefig(os.path.join(ARTEFACTS, "python-plot.png"), dpi=80)
    plt.close(fig)


def test_verify_gives_upper_bounds(tmp_path):
    r = ebcs.synthesize(PART, GRIPPER, samples=4000, seed=3, threads=1, out=tmp_path / "run")
    rows = ebcs.verify(r, cages=1, time_limit=5)
    assert len(rows) == 1
    row = rows[0]
    assert row["found"] and row["escape_energy_upper"] >= row["escape_energy"] * (1 - 1e-9)
    assert r.best.escape_energy_upper == row["escape_energy_upper"]
    assert "verify" in r.summary  # merged into summary.json, as ebcs-synthesize --verify does


def test_progress_bar_and_callback(capsys):
    seen = []
    ebcs.synthesize(PART, GRIPPER, samples=3000, threads=1,
                    progress=lambda step, done, total: seen.append((step, done, total)))
    steps = [s for s, _, _ in seen]
    assert {"sampling", "triangulation", "directions"} <= set(steps)
    assert all(0 <= d <= t for _, d, t in seen)
    assert ("sampling", 3000, 3000) in seen
    pytest.importorskip("tqdm")
    ebcs.synthesize(PART, GRIPPER, samples=3000, threads=1, progress=True)
    assert "sampling" in capsys.readouterr().err


def test_warnings_are_python_warnings():
    with pytest.warns(ebcs.EbcsWarning, match="no cage found"):
        r = ebcs.synthesize(PART, GRIPPER, samples=3000, threads=1, min_energy=1e9)
    assert r.best is None and any("no cage found" in w for w in r.warnings)
    assert "no cage" in repr(r)


def test_help_docstrings_and_stubs():
    for f in (ebcs.synthesize, ebcs.verify, ebcs.shape, ebcs.Shape, ebcs.Result,
              ebcs.read_cages):
        assert f.__doc__ and len(f.__doc__) > 40, f
    for name in ("samples", "min_energy", "angle_limit", "progress", "out"):
        assert name in ebcs.synthesize.__doc__
    here = os.path.dirname(ebcs.__file__)
    stub = open(os.path.join(here, "__init__.pyi")).read()
    assert os.path.exists(os.path.join(here, "py.typed"))
    for name in ebcs.OPTIONS:
        assert f"{name}:" in stub, f"the stub of synthesize lacks {name}"
    for name in ebcs.__all__:
        assert name in stub, name
