"""For the same inputs, ebcs.synthesize gives what ebcs-synthesize gives: cages.csv byte for
byte, the same summary fields and the same run folder, reused the same way."""
import csv
import io
import json
import os

import numpy as np
import pytest

import ebcs
from conftest import GRIPPER, PART, SMALL, run_cli

# summary.json fields that say how a run went rather than what it found.
RUN_DEPENDENT = {"timings_s", "reused"}


def summary_without_run_details(s):
    return {k: v for k, v in s.items() if k not in RUN_DEPENDENT}


@pytest.mark.parametrize("samples,cli_args,kwargs", [
    (SMALL, [], {}),
    (SMALL, ["--mode", "push", "--directions", "3", "--angle-limit", "30"],
     {"mode": "push", "directions": 3, "angle_limit": 30}),
    (8000, ["--refine", "0", "--min-energy", "0.2", "--carve-cages", "1"],
     {"refine": 0, "min_energy": 0.2, "carve_cages": 1}),
])
def test_same_files_as_the_cli(tmp_path, samples, cli_args, kwargs):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    run_cli("--part", PART, "--gripper", GRIPPER, "--samples", samples, "--seed", 3,
            "--threads", 1, "--out", cli_dir, "--quiet", *cli_args)
    r = ebcs.synthesize(PART, GRIPPER, samples=samples, seed=3, threads=1, out=py_dir, **kwargs)
    assert r.cages, "a case with cages compares more than the header"
    assert (py_dir / "cages.csv").read_bytes() == (cli_dir / "cages.csv").read_bytes()
    assert r.csv == (cli_dir / "cages.csv").read_text()
    a = json.loads((cli_dir / "summary.json").read_text())
    b = json.loads((py_dir / "summary.json").read_text())
    assert summary_without_run_details(a) == summary_without_run_details(b)
    assert r.summary == b
    assert sorted(os.listdir(cli_dir)) == sorted(os.listdir(py_dir))
    # The result's cages are the CSV's rows, in its order.
    rows = list(csv.DictReader(io.StringIO(r.csv)))
    assert len(rows) == len(r.cages)
    for row, cage in zip(rows, r.cages):
        assert int(row["direction_rank"]) == cage.direction_rank
        assert int(row["cage_rank"]) == cage.cage_rank
        for f in ("x", "y", "theta_deg", "escape_energy", "paper_energy", "potential"):
            assert float(row[f]) == pytest.approx(getattr(cage, f), rel=1e-9, abs=1e-12)
    assert [d.angle_deg for d in r.directions] == [d["angle_deg"] for d in b["directions"]]


def test_a_rerun_reuses_every_stage(tmp_path):
    out = tmp_path / "run"
    first = ebcs.synthesize(PART, GRIPPER, samples=SMALL, seed=5, threads=1, out=out)
    again = ebcs.synthesize(PART, GRIPPER, samples=SMALL, seed=5, threads=1, out=out)
    assert all(again.summary["reused"].values()), again.summary["reused"]
    assert again.csv == first.csv
    # The CLI reuses the package's folder too: the same stage files, the same provenance.
    p = run_cli("--part", PART, "--gripper", GRIPPER, "--samples", SMALL, "--seed", 5,
                "--threads", 1, "--out", out, "--quiet")
    assert json.loads((out / "summary.json").read_text())["reused"]["samples"] is True, p.stderr


def test_records_take_to_numpy_and_pandas(small_run):
    arr = small_run.cages_array()
    header = small_run.csv.splitlines()[0].split(",")
    assert list(arr.dtype.names) == header
    assert len(arr) == len(small_run.cages) > 0
    assert np.all(np.diff(arr["escape_energy"][arr["direction_rank"] == 1]) <= 0)
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame(small_run.records())
    from_csv = pd.read_csv(io.StringIO(small_run.csv))
    for col in header:
        assert np.allclose(frame[col].astype(float), from_csv[col].astype(float), rtol=1e-9)


def test_cage_table_is_the_clis(tmp_path, small_run):
    p = run_cli("--part", PART, "--gripper", GRIPPER, "--samples", SMALL, "--seed", 3,
                "--threads", 1, "--out", tmp_path / "cli", "--quiet")
    assert str(small_run) == p.stdout
