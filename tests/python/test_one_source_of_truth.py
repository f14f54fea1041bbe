"""What the Python side must agree on with the C++ comes from the C++: the sweep planner's push
angles, planners and job memory, the renderer's pair status codes, the documented tables. A
test here fails if a Python copy or a document ever disagrees with its C++ owner."""
import os
import re
import sys

import pytest

import ebcs
from conftest import SOURCE, run_cli

sys.path.insert(0, os.path.join(SOURCE, "pipelines", "sweep"))
sys.path.insert(0, os.path.join(SOURCE, "pipelines", "render"))


def test_the_planner_uses_the_cpp_push_angles():
    from ebcs_sweep import plan
    for m, lim, c in [(1, 45, 90), (2, 10, 0), (5, 45, 90), (7, 33.3, -12.5), (13, 179.9, 270)]:
        assert plan.push_angles(m, lim, c) == ebcs.push_angles(m, lim, c)
    # The very doubles the driver uses: what a run with these options records.
    src = open(os.path.join(SOURCE, "pipelines", "sweep", "ebcs_sweep", "plan.py")).read()
    assert "angle_limit * k" not in src, "plan.py repeats the push angle arithmetic"


def test_the_planner_uses_the_cpp_memory_rule_and_planners():
    from ebcs_sweep import plan
    assert plan.DEFAULT_MEM_MB_PER_SAMPLE == ebcs.DEFAULTS["stage_job_mb_per_sample"]
    for s in (1, 1000, 200000, 10_000_000):
        assert ebcs.stage_job_mem_mb(s) == ebcs.DEFAULTS["stage_job_base_mb"] + \
            -(-ebcs.DEFAULTS["stage_job_mb_per_sample"] * s // 1)
    src = open(os.path.join(SOURCE, "pipelines", "sweep", "ebcs_sweep", "plan.py")).read()
    assert "rrtconnect" not in src, "plan.py lists the planners itself"
    schema = open(os.path.join(SOURCE, "pipelines", "sweep", "schema", "sweep.schema.yaml")).read()
    enum = re.search(r"planner:\s*\{enum:\s*\[([^\]]*)\]", schema).group(1)
    assert tuple(p.strip() for p in enum.split(",")) == ebcs.VERIFY_PLANNERS
    assert f"{{{','.join(ebcs.VERIFY_PLANNERS)}}}" in run_cli("ebcs-verify", "--help").stdout.replace(" ", "")


def test_the_renderer_uses_the_cpp_status_codes():
    from ebcs_render import pictures
    rows = {code for code, name in ebcs.PAIR_STATUS.items() if name != "zero-persistence"}
    assert set(pictures.STATUS) == rows
    assert ebcs.PAIR_STATUS[0] == "cage" and pictures.STATUS[0][0] == "cage"


def test_the_documented_status_codes_are_the_cpps():
    doc = open(os.path.join(SOURCE, "docs", "formats.md")).read()
    line = next(l for l in doc.splitlines() if l.startswith("| `diagram/status`"))
    documented = {int(c) for c in re.findall(r"(\d) [a-z]", line.split("|")[3])}
    assert documented == {c for c, n in ebcs.PAIR_STATUS.items() if n != "zero-persistence"}


def test_formats_and_exit_codes():
    assert set(ebcs.FORMATS) == {"samples", "complex", "filtration", "cages", "verify"}
    doc = open(os.path.join(SOURCE, "docs", "formats.md")).read()
    for kind, (name, version) in ebcs.FORMATS.items():
        assert name in doc
    assert ebcs.EXIT_CODES == {"ok": 0, "failure": 1, "usage": 2, "bad_input": 3,
                               "broken_bound": 4}
    assert "3" in run_cli("--help").stdout  # the footer lists the exit codes


def test_a_run_job_asks_for_at_least_the_drivers_estimate():
    from ebcs_sweep import plan
    p = plan.Plan.__new__(plan.Plan)
    p.mem_mb_per_sample = plan.DEFAULT_MEM_MB_PER_SAMPLE
    for samples in (1000, 200000, 2_000_000, 10_000_000):
        for threads, dirs in ((1, 1), (2, 5), (8, 3)):
            par = min(threads, dirs)
            assert p.run_mem_mb(samples, threads, dirs) * 1_000_000 >= \
                ebcs.synthesize_peak_bytes(samples, par)
            assert p.run_mem_mb(samples, threads, dirs) >= p.mem_mb(samples) * par


def test_the_planner_takes_the_clis_direction_defaults():
    src = open(os.path.join(SOURCE, "pipelines", "sweep", "ebcs_sweep", "plan.py")).read()
    for key in ("direction", "directions", "angle_limit", "center"):
        assert f'ds.get("{key}", ebcs.DEFAULTS["{key}"])' in src, key
    assert (ebcs.DEFAULTS["direction"], ebcs.DEFAULTS["directions"], ebcs.DEFAULTS["angle_limit"],
            ebcs.DEFAULTS["center"]) == (90, 5, 45, 90)
    # The CLI's --help shows the same defaults.
    help_text = " ".join(run_cli("--help").stdout.split())
    for flag, value in (("--directions", 5), ("--angle-limit", 45), ("--center", 90)):
        assert re.search(re.escape(flag) + r" [A-Z]+:.{0,40}?=" + str(value) + r" ", help_text), flag


def test_every_executable_that_samples_has_the_same_sampling_options():
    def options(tool):
        text = run_cli(tool, "--help").stdout
        out, cur = {}, None
        for line in text.splitlines():
            m = re.match(r"\s+(?:-\w,)?(--[\w-]+)\s*(.*)", line)
            if m:
                cur = m.group(1)
                out[cur] = m.group(2).strip()
            elif cur and line.startswith(" " * 20):
                out[cur] += " " + line.strip()
        return out
    flags = ("--samples", "--seed", "--nu", "--eps", "--theta-scale-factor", "--theta-scale",
             "--depth-backend", "--radius-bound", "--rotation-center")
    sample, synth = options("ebcs-sample"), options("ebcs-synthesize")
    for f in flags:
        assert f in sample and f in synth, f
        assert sample[f] == synth[f], (f, sample[f], synth[f])


def test_the_cage_fields_come_from_the_cpp_field_table(tmp_path):
    from dataclasses import fields
    from conftest import GRIPPER, PART
    r = ebcs.synthesize(PART, GRIPPER, samples=3000, seed=1, out=tmp_path / "run", threads=1)
    header = (tmp_path / "run" / "cages.csv").read_text().splitlines()[0].split(",")
    assert [name for name, _ in ebcs.CAGE_FIELDS] == header
    declared = [f.name for f in fields(ebcs.Cage)]
    assert declared[:len(header)] == header, "ebcs.Cage's attributes are cages.csv's columns"
    assert r.cages_array().dtype.names == tuple(header)
    # The reader's dicts hold every field of the table, the unreported ones too.
    cages = ebcs.read_cages(str(tmp_path / "run" / "cages-0.h5"))["directions"][0]["cages"]
    assert cages and set(header[3:]) | {"escape_level", "escape_event", "pair",
                                        "tetrahedron"} == set(cages[0])
