"""The sweep workflow (issue: sweeps that scale out): results, resume after SIGKILL, cell
summaries equal to ebcs-synthesize, what a change reruns, refused configs.

Run by CTest (tests/sweep/CMakeLists.txt) with Debian's python3; EBCS_BIN_DIR and
EBCS_SOURCE_DIR come from CTest."""
import csv
import glob
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from sweep_support import (BIN, SAMPLES, SRC, SWEEP, TempDir, job_counts, load_json, read_bytes,  # noqa: E402
                           result_files, run_sweep, small_config, write_config)

CELLS = 8  # 2 parts x 2 grippers x 2 direction sets
# The small config's direction sets as ebcs-synthesize flags.
SET_FLAGS = (("down", ["--mode", "gravity", "--direction", "90"]),
             ("push3", ["--mode", "push", "--directions", "3", "--angle-limit", "30",
                        "--center", "90"]))


def check_cells_equal_synthesize(test, out, part, gripper, refine):
    """Each direction set's cell of (obj3, parallel_jaw_fig5) in sweep folder `out` against a
    direct ebcs-synthesize run with --refine `refine`: summary.json field for field (timings,
    reuse flags and input paths aside) and cages.csv byte for byte. Returns the cell folders."""
    cell_dirs = []
    for dset, flags in SET_FLAGS:
        with TempDir() as d:
            cmd = [os.path.join(BIN, "ebcs-synthesize"), "--part", part, "--gripper", gripper,
                   "--samples", str(SAMPLES), "--seed", "1", *flags, "--min-energy", "0.5",
                   "--refine", str(refine), "--out", d, "--quiet"]
            r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            test.assertEqual(r.returncode, 0, r.stdout)
            direct = load_json(os.path.join(d, "summary.json"))
            cell_dir = os.path.join(out, "cells", "obj3", "parallel_jaw_fig5", dset,
                                    f"s{SAMPLES}-seed1-t1")
            cell = load_json(os.path.join(cell_dir, "summary.json"))
            for summary in (direct, cell):
                summary.pop("timings_s", None)
                summary.pop("reused", None)
                summary["parameters"].pop("part")
                summary["parameters"].pop("gripper")
            test.assertEqual(cell, direct, dset)
            test.assertTrue(direct["directions"], dset)
            test.assertEqual("refinement" in cell, refine > 0, dset)
            test.assertEqual(read_bytes(os.path.join(cell_dir, "cages.csv")),
                             read_bytes(os.path.join(d, "cages.csv")), dset)
            cell_dirs.append(cell_dir)
    return cell_dirs


class Sweep(unittest.TestCase):
    """The stage-wise DAG (job_size: stage): a job per stage and distinct direction."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = TempDir()
        cls.root = cls.tmp.__enter__()
        cls.config = write_config(cls.root, small_config(job_size="stage"))
        cls.a = os.path.join(cls.root, "a")
        r = run_sweep(cls.config, cls.a, "--jobs", "2")
        if r.returncode != 0:
            raise AssertionError("the uninterrupted sweep failed:\n" + r.stdout[-4000:])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.__exit__(None, None, None)

    def rows(self, name):
        with open(os.path.join(self.a, name)) as f:
            return list(csv.DictReader(f))

    def test_aggregate_has_a_row_per_cell_in_order_and_temp_files_are_gone(self):
        rows = self.rows("aggregate.csv")
        self.assertEqual(len(rows), CELLS)
        for col in ("part", "gripper", "direction_set", "samples", "seed", "best_escape_energy",
                    "best_angle_deg", "best_x", "best_y", "best_theta_deg", "cages",
                    "reachable_cages", "hidden_fraction", "bytes_kept"):
            self.assertIn(col, rows[0])
        keys = [(r["part"], r["gripper"], r["direction_set"]) for r in rows]
        self.assertEqual(keys, sorted(keys))
        self.assertEqual({r["part"] for r in rows}, {"obj1", "obj3"})
        self.assertIn("parallel-jaw-jaw_width3.8-jaw_height6.1-opening12", {r["gripper"] for r in rows})
        self.assertTrue(any(int(r["cages"]) > 0 for r in rows), "no cell found a cage")
        for r in rows:
            self.assertLess(int(r["bytes_kept"]), 10 * 2**20)
            self.assertGreater(float(r["hidden_fraction"]), 0)
            summary = load_json(os.path.join(
                self.a, "cells", r["part"], r["gripper"], r["direction_set"],
                f"s{SAMPLES}-seed1-t1", "summary.json"))
            best = summary["best"]
            if best is None:
                self.assertEqual(r["best_escape_energy"], "")
            else:
                self.assertAlmostEqual(float(r["best_escape_energy"]), float(best["escape_energy"]))
                self.assertAlmostEqual(float(r["best_angle_deg"]), best["angle_deg"])
        # Pictures: the sweep's report, and per cell a report (and best.svg with a cage).
        self.assertTrue(os.path.exists(os.path.join(self.a, "report.html")))
        for r in rows:
            cdir = os.path.join(self.a, "cells", r["part"], r["gripper"], r["direction_set"],
                                f"s{SAMPLES}-seed1-t1")
            self.assertTrue(os.path.exists(os.path.join(cdir, "report.html")))
            self.assertEqual(os.path.exists(os.path.join(cdir, "best.svg")),
                             r["best_escape_energy"] != "", cdir)
        # Every cage of every cell, with its cell's keys.
        cages = self.rows("cages.csv")
        self.assertEqual(len(cages), sum(int(r["cages"]) for r in rows))
        # Stage files were temporary: nothing big is left (and no direction job wrote a
        # filtration file, which no job reads).
        self.assertEqual(glob.glob(os.path.join(self.a, "work", "**", "*.h5"), recursive=True), [])
        timings = self.rows("timings.csv")
        stages = {t["stage"] for t in timings}
        self.assertEqual(stages, {"sample", "triangulate", "direction", "summary"})
        # One direction job (filtration, then persistence per mode) per distinct direction:
        # 60, 90, 120 per run, 90 shared by both sets and computed for both modes.
        directions = [t for t in timings if t["stage"] == "direction"]
        self.assertEqual(len(directions), 4 * 3)
        self.assertEqual(sorted({(t["direction"], t["mode"]) for t in directions}),
                         [("120", "push"), ("60", "push"), ("90", "gravity+push")])

    def test_a_finished_sweep_has_nothing_left_to_do(self):
        r = run_sweep(self.config, self.a, "--dry-run", "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertEqual(job_counts(r.stdout), {}, r.stdout)

    def test_cell_summary_equals_ebcs_synthesize(self):
        cfg = small_config(job_size="stage")
        for cell_dir in check_cells_equal_synthesize(self, self.a, cfg["parts"][1],
                                                     cfg["grippers"][0], refine=0):
            timings = load_json(os.path.join(cell_dir, "timings.json"))
            self.assertTrue(all(timings["reused"].values()))

    def test_killed_sweep_resumes_to_identical_results(self):
        b = os.path.join(self.root, "b")
        p = subprocess.Popen([SWEEP, self.config, "--out", b, "--jobs", "2"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             start_new_session=True)
        deadline = time.time() + 300
        # Mid-run: some complex exists, the aggregate does not.
        while time.time() < deadline and p.poll() is None:
            if glob.glob(os.path.join(b, "work", "**", "complex.h5"), recursive=True) and \
                    glob.glob(os.path.join(b, "work", "**", "cages-*.h5"), recursive=True):
                break
            time.sleep(0.05)
        self.assertIsNone(p.poll(), "the sweep ended before it could be killed")
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        self.assertFalse(os.path.exists(os.path.join(b, "aggregate.csv")))
        r = run_sweep(self.config, b, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stdout[-4000:])
        files = result_files(self.a)
        self.assertEqual(result_files(b), files)
        self.assertGreater(len(files), CELLS)
        for f in files:
            self.assertEqual(read_bytes(os.path.join(b, f)), read_bytes(os.path.join(self.a, f)), f)

    def test_grids_run_the_union_of_their_cells(self):
        # Two grids in one sweep: (obj1, obj3) x the jaw file x both sets, and obj3 x the
        # generated jaw x push3. Every cell is one of the full grid's, so its files must be
        # the same bytes; the generated jaw's direction 90 is pushed only (no gravity set).
        cfg = small_config(job_size="stage")
        del cfg["parts"], cfg["grippers"], cfg["direction_sets"]
        full = small_config(job_size="stage")
        cfg["grids"] = [
            {"parts": full["parts"], "grippers": full["grippers"][:1],
             "direction_sets": full["direction_sets"]},
            {"parts": full["parts"][1:], "grippers": full["grippers"][1:],
             "direction_sets": full["direction_sets"][1:]},
        ]
        g = os.path.join(self.root, "grids")
        r = run_sweep(write_config(self.root, cfg, "grids.yaml"), g, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stdout[-4000:])
        with open(os.path.join(g, "aggregate.csv")) as f:
            rows = list(csv.DictReader(f))
        gen = "parallel-jaw-jaw_width3.8-jaw_height6.1-opening12"
        self.assertEqual([(r["part"], r["gripper"], r["direction_set"]) for r in rows], [
            ("obj1", "parallel_jaw_fig5", "down"), ("obj1", "parallel_jaw_fig5", "push3"),
            ("obj3", gen, "push3"),
            ("obj3", "parallel_jaw_fig5", "down"), ("obj3", "parallel_jaw_fig5", "push3")])
        cells = [f for f in result_files(g) if f.startswith("cells")]
        self.assertEqual(len([f for f in cells if f.endswith("summary.json")]), 5)
        for f in cells:
            self.assertEqual(read_bytes(os.path.join(g, f)), read_bytes(os.path.join(self.a, f)), f)
        with open(os.path.join(g, "timings.csv")) as f:
            directions = [t for t in csv.DictReader(f) if t["stage"] == "direction"]
        self.assertEqual(len(directions), 9)
        self.assertEqual({t["mode"] for t in directions if t["gripper"] == gen}, {"push"})
        self.assertEqual({t["mode"] for t in directions if t["direction"] == "90"
                          and t["gripper"] != gen}, {"gravity+push"})

    def test_direction_jobs_write_a_filtration_file_only_when_it_is_kept(self):
        # No job reads a direction's filtration file: with temporary intermediates it is not
        # written at all (--no-filtration-files), with keep_intermediates it is.
        for keep in (False, True):
            with TempDir() as d:
                cfg = write_config(d, small_config(job_size="stage", keep_intermediates=keep))
                r = run_sweep(cfg, os.path.join(d, "out"), "--dry-run", "--", "--printshellcmds")
                self.assertEqual(r.returncode, 0, r.stdout)
                lines = [ln for ln in r.stdout.splitlines() if "direction.sh" in ln]
                self.assertEqual(len(lines), 12, r.stdout)
                for ln in lines:
                    self.assertEqual("--no-filtration-files" in ln, not keep, ln)

    def test_a_change_reruns_only_what_depends_on_it(self):
        c = os.path.join(self.root, "c")
        keep = write_config(self.root, small_config(job_size="stage", keep_intermediates=True), "keep.yaml")
        r = run_sweep(keep, c, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stdout[-4000:])
        self.assertEqual(len(glob.glob(os.path.join(c, "work", "**", "filtration.h5"),
                                       recursive=True)), 12)
        # A new push set: one new direction (100) per run; 60 and 90 are kept.
        cfg = small_config(job_size="stage", keep_intermediates=True)
        cfg["direction_sets"][1] = {"name": "push3", "mode": "push", "angles": [60, 90, 100]}
        changed = write_config(self.root, cfg, "keep.yaml")
        r = run_sweep(changed, c, "--dry-run", "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertEqual(job_counts(r.stdout),
                         {"direction": 4, "summary": 4, "aggregate": 1, "all": 1}, r.stdout)
        # A persistence option: every direction and summary job, no sampling or triangulation.
        cfg = small_config(job_size="stage", keep_intermediates=True, options={"min-energy": 0.25})
        changed = write_config(self.root, cfg, "keep.yaml")
        r = run_sweep(changed, c, "--dry-run", "--quiet")
        self.assertEqual(job_counts(r.stdout),
                         {"direction": 12, "summary": 8, "aggregate": 1, "all": 1}, r.stdout)
        # A filtration option (escape carving): the same jobs, no sampling or triangulation.
        cfg = small_config(job_size="stage", keep_intermediates=True, options={"min-energy": 0.5, "carve-cages": 1})
        changed = write_config(self.root, cfg, "keep.yaml")
        r = run_sweep(changed, c, "--dry-run", "--quiet")
        self.assertEqual(job_counts(r.stdout),
                         {"direction": 12, "summary": 8, "aggregate": 1, "all": 1}, r.stdout)
        # A summary option: the summaries only.
        cfg = small_config(job_size="stage", keep_intermediates=True, options={"min-energy": 0.5, "top": 3})
        changed = write_config(self.root, cfg, "keep.yaml")
        r = run_sweep(changed, c, "--dry-run", "--quiet")
        self.assertEqual(job_counts(r.stdout), {"summary": 8, "aggregate": 1, "all": 1}, r.stdout)
        # Back to the original: nothing to do.
        keep = write_config(self.root, small_config(job_size="stage", keep_intermediates=True), "keep.yaml")
        r = run_sweep(keep, c, "--dry-run", "--quiet")
        self.assertEqual(job_counts(r.stdout), {}, r.stdout)


class RefinedSweep(unittest.TestCase):
    """options.refine >= 1: one ebcs-synthesize job per cell (refined samples depend on the
    cell's directions); the cell summary still equals a direct run's, field for field."""

    def test_refined_cells_equal_ebcs_synthesize_and_rerun_alone(self):
        cfg = small_config(parts=small_config()["parts"][1:], grippers=small_config()["grippers"][:1],
                           options={"min-energy": 0.5, "refine": 1}, keep_intermediates=True)
        with TempDir() as root:
            out = os.path.join(root, "out")
            config = write_config(root, cfg)
            r = run_sweep(config, out, "--jobs", "2")
            self.assertEqual(r.returncode, 0, r.stdout[-4000:])
            with open(os.path.join(out, "timings.csv")) as f:
                self.assertEqual({t["stage"] for t in csv.DictReader(f)}, {"refined", "summary"})
            check_cells_equal_synthesize(self, out, cfg["parts"][0], cfg["grippers"][0], refine=1)
            # The scaling table times the refined jobs (there are no stage jobs to time).
            sys.path.insert(0, os.path.join(SRC, "pipelines", "sweep"))
            from ebcs_sweep import scaling
            rows = scaling.build_table(out)
            self.assertEqual(scaling.stages_in(rows), scaling.REFINED_STAGES)
            self.assertGreater(rows[0]["refined_s"], 0)
            self.assertIsNone(rows[0]["sample_s"])
            # A new push set: only its cell's refined job and summary run again.
            cfg["direction_sets"][1] = {"name": "push3", "mode": "push", "angles": [60, 90, 100]}
            r = run_sweep(write_config(root, cfg), out, "--dry-run", "--quiet")
            self.assertEqual(r.returncode, 0, r.stdout)
            self.assertEqual(job_counts(r.stdout),
                             {"refined": 1, "summary": 1, "aggregate": 1, "all": 1}, r.stdout)


class BadConfigs(unittest.TestCase):
    def refused(self, cfg, expect, text=None):
        with TempDir() as d:
            if text is not None:
                path = os.path.join(d, "sweep.yaml")
                with open(path, "w") as f:
                    f.write(text)
            else:
                path = write_config(d, cfg)
            out = os.path.join(d, "out")
            r = run_sweep(path, out)
            self.assertEqual(r.returncode, 2, r.stdout)
            self.assertIn(expect, r.stdout)
            self.assertIn("sweep.yaml", r.stdout)
            self.assertFalse(os.path.exists(out), "a refused config created the output folder")

    def test_unknown_key(self):
        self.refused(small_config(sample=[100]), "unknown key 'sample' (did you mean 'samples'?)")

    def test_missing_file(self):
        self.refused(small_config(parts=["no/such/part.wkt"]), "part file 'no/such/part.wkt' not found")

    def test_glob_matching_nothing(self):
        self.refused(small_config(parts=["nothing-*.wkt"]), "matches no part file")

    def test_negative_samples(self):
        self.refused(small_config(samples=[-5]), "samples[0] must be a whole number >= 1, not -5")
        self.refused(small_config(samples=[100, 100]), "samples lists a value twice")
        self.refused(small_config(samples="many"),
                     "samples must be a whole number >= 1 or a list of them, not 'many'")

    def test_malformed_angle_list(self):
        cfg = small_config()
        cfg["direction_sets"][1] = {"name": "p", "mode": "push", "angles": "60,90"}
        self.refused(cfg, "direction_sets[1].angles must be a list, not '60,90'")
        cfg["direction_sets"][1] = {"name": "p", "mode": "push", "angles": [60, "x"]}
        self.refused(cfg, "direction_sets[1].angles[1] must be a number, not 'x'")
        cfg["direction_sets"][1] = {"name": "p", "mode": "push", "angles": [60, float("inf")]}
        self.refused(cfg, "each angle must be a finite number")
        cfg["direction_sets"][1] = {"name": "p", "mode": "push", "angles": [60, 60]}
        self.refused(cfg, "lists a direction twice")
        cfg["direction_sets"][1] = {"name": "p", "mode": "push", "angles": [60], "directions": 3}
        self.refused(cfg, "'angles' cannot be given together with 'directions'")
        cfg["direction_sets"][1] = {"name": "p", "mode": "push", "angle_limit": 200}
        self.refused(cfg, "direction_sets[1].angle_limit must be a number in [0, 180), not 200")

    def test_empty_grid(self):
        self.refused(small_config(parts=[]), "the grid is empty")
        self.refused(small_config(direction_sets=[]), "the grid is empty")
        self.refused(small_config(seeds=[]), "the grid is empty")

    def test_two_sets_with_one_name(self):
        cfg = small_config()
        cfg["direction_sets"][1]["name"] = "down"
        self.refused(cfg, "two direction sets are named 'down'")

    def test_grids(self):
        grid = {k: small_config()[k] for k in ("parts", "grippers", "direction_sets")}
        cfg = small_config(grids=[grid])
        self.refused(cfg, "'parts' cannot be given together with 'grids'")
        cfg = small_config(grids=[dict(grid, part=[])])
        for k in ("parts", "grippers", "direction_sets"):
            del cfg[k]
        self.refused(cfg, "grids[0]: unknown key 'part' (did you mean 'parts'?)")
        other = dict(grid, direction_sets=[{"name": "down", "mode": "gravity", "direction": 45}])
        cfg["grids"] = [grid, other]
        self.refused(cfg, "grids[1]: direction_sets[0] ('down'): two direction sets are named 'down'")
        cfg["grids"] = []
        self.refused(cfg, "grids: the grid is empty")

    def test_options(self):
        self.refused(small_config(options={"min-enrgy": 1}), "(did you mean 'min-energy'?)")
        self.refused(small_config(options={"samples": 10}), "set by the sweep itself")
        self.refused(small_config(options={"refine": -1}), "options.refine must be a whole number")
        self.refused(small_config(options={"refine-first-fraction": 0.5}),
                     "options.refine-first-fraction needs options.refine >= 1")
        self.refused(small_config(options={"refine": 1, "refine-first-fraction": 1.5}),
                     "options.refine-first-fraction must be in (0, 1]")
        self.refused(small_config(options={"refine": 1, "time-budget": 10}),
                     "options.time-budget cannot be used in a sweep")

    def test_generator_parameter(self):
        cfg = small_config()
        cfg["grippers"][1] = {"generator": "parallel-jaw", "jaw_widht": 3, "jaw_height": 6,
                              "opening": 10}
        self.refused(cfg, "'jaw_widht' is not a parameter of the parallel-jaw generator")

    def test_mode_mismatch(self):
        cfg = small_config()
        cfg["direction_sets"][0] = {"name": "g", "mode": "gravity", "angles": [1, 2]}
        self.refused(cfg, "'angles' does not fit mode gravity")

    def test_job_size(self):
        self.refused(small_config(job_size="tiny"),
                     "job_size must be one of auto, stage, run, not 'tiny'")

    def test_structure_is_the_schemas(self):
        # Each from the schema (ebcs_sweep/schema.py), in the words of the config's keys.
        cfg = small_config()
        del cfg["samples"]
        self.refused(cfg, "sweep.yaml: missing key 'samples'")
        cfg = small_config()
        del cfg["grippers"]
        self.refused(cfg, "missing key 'grippers' (or give 'grids')")
        cfg = small_config()
        cfg["direction_sets"][0]["mode"] = "pusch"
        self.refused(cfg, "direction_sets[0].mode must be one of gravity, push, not 'pusch' "
                     "(did you mean 'push'?)")
        cfg = small_config()
        cfg["direction_sets"][0]["angel_limit"] = 3
        self.refused(cfg, "direction_sets[0]: unknown key 'angel_limit' (did you mean 'angle_limit'?)")
        self.refused(small_config(verify={"planer": "lattice"}),
                     "verify: unknown key 'planer' (did you mean 'planner'?)")
        self.refused(small_config(verify={"time_limit": 0}), "verify.time_limit must be a number > 0")
        self.refused(small_config(render="yes"), "render must be true or false, not 'yes'")
        self.refused(small_config(cells_per_job=0), "cells_per_job must be a whole number >= 1, not 0")

    def test_not_yaml(self):
        self.refused(None, "not valid YAML (line 3", text="name: x\nparts: [a, b\n")


class SweepVerify(unittest.TestCase):
    """verify: in a sweep config runs ebcs-verify per cell; the aggregate gets the interval."""

    def test_interval_of_each_cells_best_cage(self):
        with TempDir() as d:
            cfg = small_config(parts=[small_config()["parts"][1]],
                               grippers=[small_config()["grippers"][0]],
                               direction_sets=[{"name": "down", "mode": "gravity"}],
                               # A limit, not a timing: the planner stops once it finds a
                               # path (about 1 s here), and a loaded machine needs more.
                               verify={"planner": "lattice", "time_limit": 10, "cages": 1})
            out = os.path.join(d, "out")
            r = run_sweep(write_config(d, cfg), out, "--jobs", "2")
            self.assertEqual(r.returncode, 0, r.stdout[-3000:])
            with open(os.path.join(out, "aggregate.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(len(rows), 1)
            lower, upper = rows[0]["best_escape_energy"], rows[0]["best_escape_energy_upper"]
            self.assertNotEqual(lower, "", "no cage to verify")
            self.assertNotIn(upper, ("", "none"))
            self.assertLessEqual(float(lower), float(upper))
            cell = os.path.join(out, "cells", "obj3", "parallel_jaw_fig5", "down", f"s{SAMPLES}-seed1-t1")
            self.assertTrue(os.path.exists(os.path.join(cell, "verify.h5")))
            s = load_json(os.path.join(cell, "summary.json"))
            self.assertEqual(s["verify"]["planner"], "lattice")
            self.assertNotIn("verify_seconds", s["directions"][0]["cages"][0])

    def test_bad_verify_options(self):
        BadConfigs.refused(self, small_config(verify={"planer": "lattice"}),
                           "verify: unknown key 'planer' (did you mean 'planner'?)")
        BadConfigs.refused(self, small_config(verify={"planner": "astar"}),
                           "verify.planner must be one of lattice, rrtstar")


class Failures(unittest.TestCase):
    """A failing cell among good ones: the sweep completes, names it, exits 1, and a rerun
    after the fix redoes only it; a job killed outright is retried (--retries) or redone."""

    def statuses(self, out):
        with open(os.path.join(out, "aggregate.csv")) as f:
            return {(r["part"], r["direction_set"]): r["status"] for r in csv.DictReader(f)}

    def test_a_failing_cell_is_recorded_and_a_rerun_redoes_only_it(self):
        for job_size, log_name in (("run", "run.log"), ("stage", "sample.log")):
            with self.subTest(job_size=job_size), TempDir() as d:
                bad = os.path.join(d, "bad.wkt")
                with open(bad, "w") as f:
                    f.write("POLYGON((0 0, 1 0))\n")
                good = small_config()["parts"][1]
                cfg = small_config(parts=[good, bad], grippers=small_config()["grippers"][:1],
                                   job_size=job_size)
                config = write_config(d, cfg)
                out = os.path.join(d, "out")
                r = run_sweep(config, out, "--jobs", "2")
                self.assertEqual(r.returncode, 1, r.stdout[-3000:])
                log = os.path.join("logs", "work", "bad", "parallel_jaw_fig5",
                                   f"s{SAMPLES}-seed1-t1", log_name)
                self.assertIn(log, r.stdout)
                with open(os.path.join(out, log)) as f:
                    self.assertIn("bad.wkt", f.read())
                st = self.statuses(out)
                self.assertEqual(st[("obj3", "down")], "ok")
                self.assertEqual(st[("obj3", "push3")], "ok")
                for dset in ("down", "push3"):
                    self.assertTrue(st[("bad", dset)].startswith("failed: exit 3 (bad input)"),
                                    st)
                    self.assertIn(f"(log: {log})", st[("bad", dset)])
                with open(os.path.join(out, "failures.csv")) as f:
                    failed = list(csv.DictReader(f))
                self.assertEqual([(x["part"], x["direction_set"], x["log"]) for x in failed],
                                 [("bad", "down", log), ("bad", "push3", log)])
                self.assertTrue(os.path.exists(os.path.join(out, "report.html")))
                # The fix, then the same command: only the failed cells are computed.
                good_summary = os.path.join(out, "cells", "obj3", "parallel_jaw_fig5", "down",
                                            f"s{SAMPLES}-seed1-t1", "summary.json")
                before = os.stat(good_summary).st_mtime_ns
                shutil.copy(good, bad)
                r = run_sweep(config, out, "--jobs", "2")
                self.assertEqual(r.returncode, 0, r.stdout[-3000:])
                self.assertEqual(os.stat(good_summary).st_mtime_ns, before)
                self.assertEqual(set(self.statuses(out).values()), {"ok"})
                with open(os.path.join(out, "failures.csv")) as f:
                    self.assertEqual(len(list(csv.DictReader(f))), 0)
                self.assertEqual(os.listdir(out).count("failures"), 0)

    def test_a_killed_job_is_retried_or_redone_to_the_same_results(self):
        with TempDir() as d:
            cfg = small_config(grippers=small_config()["grippers"][:1])
            config = write_config(d, cfg)
            ref = os.path.join(d, "ref")
            self.assertEqual(run_sweep(config, ref, "--jobs", "2").returncode, 0)
            # Every run job's first attempt is killed (SIGKILL, no failure record).
            env = dict(os.environ, EBCS_SWEEP_TEST_KILL_ONCE=os.path.join(d, "marks1"))
            retried = os.path.join(d, "retried")
            r = run_sweep(config, retried, "--jobs", "2", "--retries", "1", env=env)
            self.assertEqual(r.returncode, 0, r.stdout[-3000:])
            env = dict(os.environ, EBCS_SWEEP_TEST_KILL_ONCE=os.path.join(d, "marks2"))
            redone = os.path.join(d, "redone")
            r = run_sweep(config, redone, "--jobs", "2", env=env)
            self.assertEqual(r.returncode, 1, r.stdout[-3000:])
            self.assertTrue(all(s.startswith("failed: no result") for s in
                                self.statuses(redone).values()), self.statuses(redone))
            r = run_sweep(config, redone, "--jobs", "2", env=env)
            self.assertEqual(r.returncode, 0, r.stdout[-3000:])
            files = result_files(ref)
            for out in (retried, redone):
                self.assertEqual(result_files(out), files)
                for f in files:
                    self.assertEqual(read_bytes(os.path.join(out, f)),
                                     read_bytes(os.path.join(ref, f)), f)


class RunJobs(unittest.TestCase):
    """job_size auto (locally at any sample count): one run job per (part, gripper, samples,
    seed, threads), the same bytes as the stage-wise jobs."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = TempDir()
        cls.root = cls.tmp.__enter__()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.__exit__(None, None, None)

    def test_run_jobs_equal_stage_jobs_byte_for_byte(self):
        auto = write_config(self.root, small_config(), "auto.yaml")
        r = run_sweep(auto, os.path.join(self.root, "dry"), "--dry-run", "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertEqual(job_counts(r.stdout), {"gripper": 1, "run": 4, "aggregate": 1, "all": 1},
                         r.stdout)
        run = os.path.join(self.root, "run")
        r = run_sweep(auto, run, "--jobs", "2", "--progress-interval", "0.2")
        self.assertEqual(r.returncode, 0, r.stdout[-4000:])
        # Progress lines in a batch log (stdout here is no terminal).
        lines = [ln for ln in r.stdout.splitlines() if ln.startswith("ebcs-sweep: ")
                 and "cells done" in ln]
        self.assertTrue(lines, r.stdout[-3000:])
        self.assertTrue(lines[-1].startswith(f"ebcs-sweep: {CELLS}/{CELLS} cells done, 0 failed"),
                        lines[-1])
        stage = os.path.join(self.root, "stage")
        r = run_sweep(write_config(self.root, small_config(job_size="stage"), "stage.yaml"),
                      stage, "--jobs", "2", "--no-progress")
        self.assertEqual(r.returncode, 0, r.stdout[-4000:])
        files = result_files(stage)
        self.assertEqual(result_files(run), files)
        self.assertGreater(len(files), CELLS)
        for f in files:
            self.assertEqual(read_bytes(os.path.join(run, f)), read_bytes(os.path.join(stage, f)), f)
        with open(os.path.join(run, "timings.csv")) as f:
            self.assertEqual({t["stage"] for t in csv.DictReader(f)}, {"run"})
        self.assertEqual(glob.glob(os.path.join(run, "work", "**", "*.h5"), recursive=True), [])
        cfg = small_config()
        for cell_dir in check_cells_equal_synthesize(self, run, cfg["parts"][1],
                                                     cfg["grippers"][0], refine=0):
            timings = load_json(os.path.join(cell_dir, "timings.json"))
            self.assertFalse(any(timings["reused"][k] for k in
                                 ("samples", "complex", "filtration", "persistence")))
        # A finished sweep has nothing left to do; a cell removed by hand is redone alone.
        r = run_sweep(auto, run, "--dry-run", "--quiet")
        self.assertEqual(job_counts(r.stdout), {}, r.stdout)
        gone = os.path.join(run, "cells", "obj1", "parallel_jaw_fig5", "push3",
                            f"s{SAMPLES}-seed1-t1")
        shutil.rmtree(gone)
        r = run_sweep(auto, run, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stdout[-4000:])
        self.assertEqual(read_bytes(os.path.join(gone, "summary.json")),
                         read_bytes(os.path.join(stage, os.path.relpath(gone, run), "summary.json")))

    def test_kept_stage_files_lie_where_the_stage_jobs_leave_them(self):
        out = os.path.join(self.root, "keep")
        cfg = small_config(keep_intermediates=True, parts=small_config()["parts"][1:],
                           grippers=small_config()["grippers"][:1], render=False)
        r = run_sweep(write_config(self.root, cfg, "keep.yaml"), out, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stdout[-4000:])
        run = os.path.join(out, "work", "obj3", "parallel_jaw_fig5", f"s{SAMPLES}-seed1-t1")
        kept = sorted(os.path.relpath(p, run) for p in
                      glob.glob(os.path.join(run, "**", "*.h5"), recursive=True))
        self.assertEqual(kept, ["complex.h5", "dir/a120/out/cages-push.h5",
                                "dir/a120/out/filtration.h5", "dir/a60/out/cages-push.h5",
                                "dir/a60/out/filtration.h5", "dir/a90/out/cages-gravity.h5",
                                "dir/a90/out/cages-push.h5", "dir/a90/out/filtration.h5",
                                "samples.h5"])

    def test_on_a_terminal_the_progress_line_is_the_display(self):
        import pty
        cfg = small_config(parts=small_config()["parts"][1:], grippers=small_config()["grippers"][:1],
                           render=False)
        out = os.path.join(self.root, "tty")
        master, slave = pty.openpty()
        p = subprocess.Popen([SWEEP, write_config(self.root, cfg, "tty.yaml"), "--out", out,
                              "--jobs", "2"], stdin=slave, stdout=slave, stderr=slave)
        os.close(slave)
        seen = b""
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:
                break
            if not chunk:
                break
            seen += chunk
        os.close(master)
        self.assertEqual(p.wait(), 0, seen[-2000:])
        text = seen.decode(errors="replace")
        self.assertIn("\r", text)
        self.assertIn("ebcs-sweep: 2/2 cells done, 0 failed", text)
        self.assertNotIn("Select jobs to execute", text)  # Snakemake's lines: in the log
        with open(os.path.join(out, "logs", "snakemake.log")) as f:
            self.assertIn("Select jobs to execute", f.read())

    def test_threads_default_to_one_for_small_cells(self):
        cfg = small_config()
        del cfg["threads"]
        r = run_sweep(write_config(self.root, cfg, "nothreads.yaml"),
                      os.path.join(self.root, "nothreads"), "--dry-run")
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertIn(f"s{SAMPLES}-seed1-t1", r.stdout)
        self.assertNotIn(f"s{SAMPLES}-seed1-t2", r.stdout)


class Version(unittest.TestCase):
    """ebcs-synthesize (and so every cell summary) refuses stage files of another version."""

    def test_files_of_another_version_are_redone(self):
        import h5py
        with TempDir() as d:
            cmd = [os.path.join(BIN, "ebcs-synthesize"), "--part",
                   small_config()["parts"][1], "--gripper", small_config()["grippers"][0],
                   "--samples", "3000", "--out", d, "--quiet"]
            self.assertEqual(subprocess.run(cmd, capture_output=True).returncode, 0)
            subprocess.run(cmd, capture_output=True)
            self.assertTrue(all(load_json(os.path.join(d, "summary.json"))["reused"].values()))
            with h5py.File(os.path.join(d, "cages-0.h5"), "r+") as f:
                f["provenance"].attrs["version"] = "0.0.0-other"
            self.assertEqual(subprocess.run(cmd, capture_output=True).returncode, 0)
            reused = load_json(os.path.join(d, "summary.json"))["reused"]
            self.assertEqual(reused, {"samples": True, "complex": True, "filtration": True,
                                      "persistence": False})
            with h5py.File(os.path.join(d, "samples.h5"), "r+") as f:
                f["provenance"].attrs["version"] = "0.0.0-other"
            self.assertEqual(subprocess.run(cmd, capture_output=True).returncode, 0)
            self.assertFalse(load_json(os.path.join(d, "summary.json"))["reused"]["samples"])


class Scaling(unittest.TestCase):
    """A small scaling study and the table behind the paper's Fig. 7."""

    def test_scaling_table(self):
        with TempDir() as d:
            cfg = small_config(parts=[small_config()["parts"][1]],
                               grippers=[small_config()["grippers"][0]],
                               direction_sets=[{"name": "down", "mode": "gravity"}],
                               samples=[3000, 6000], threads=[1, 2], job_size="stage")
            out = os.path.join(d, "out")
            r = run_sweep(write_config(d, cfg), out, "--jobs", "2")
            self.assertEqual(r.returncode, 0, r.stdout[-3000:])
            # The sweep's report draws the paper's Fig. 7 from the same table.
            with open(os.path.join(out, "report.html")) as f:
                report = f.read()
            for chart in ("fig7-time", "fig7-memory", "fig7-energy", "fig7-ratio"):
                self.assertIn(f'id="{chart}"', report)
            script = os.path.join(SRC, "scripts", "sweep-scaling-table.py")
            r = subprocess.run([sys.executable, script, out], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
            self.assertEqual(r.returncode, 0, r.stdout)
            with open(os.path.join(out, "scaling.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual([(r["samples"], r["threads"]) for r in rows],
                             [("3000", "1"), ("3000", "2"), ("6000", "1"), ("6000", "2")])
            for r in rows:
                self.assertGreater(float(r["triangulate_s"]), 0)
                self.assertGreater(float(r["total_s"]), float(r["triangulate_s"]))
            # Same results on 1 and 2 threads (determinism), and the ratio at the largest s is 1.
            with open(os.path.join(out, "aggregate.csv")) as f:
                cells = list(csv.DictReader(f))
            by = {(c["samples"], c["threads"]): c["best_escape_energy"] for c in cells}
            self.assertEqual(by[("3000", "1")], by[("3000", "2")])
            self.assertEqual(by[("6000", "1")], by[("6000", "2")])
            self.assertNotEqual(by[("6000", "1")], "", "no cage at 6000 samples")
            self.assertAlmostEqual(float(rows[2]["ratio_to_largest_mean"]), 1.0)

    def test_a_sweep_of_run_jobs_times_each_run(self):
        with TempDir() as d:
            cfg = small_config(parts=[small_config()["parts"][1]],
                               grippers=[small_config()["grippers"][0]],
                               direction_sets=[{"name": "down", "mode": "gravity"}],
                               samples=[3000, 6000], render=True)
            out = os.path.join(d, "out")
            r = run_sweep(write_config(d, cfg), out, "--jobs", "2")
            self.assertEqual(r.returncode, 0, r.stdout[-3000:])
            with open(os.path.join(out, "report.html")) as f:
                self.assertIn('id="fig7-time"', f.read())
            script = os.path.join(SRC, "scripts", "sweep-scaling-table.py")
            r = subprocess.run([sys.executable, script, out], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
            self.assertEqual(r.returncode, 0, r.stdout)
            self.assertIn("run_s", r.stdout)
            with open(os.path.join(out, "scaling.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertTrue(all(float(r["run_s"]) > 0 for r in rows), rows)

    def test_bundled_sweep_configs_are_valid(self):
        sys.path.insert(0, os.path.join(SRC, "pipelines", "sweep"))
        from ebcs_sweep import plan as planmod
        folder = os.path.join(SRC, "configs", "sweeps")
        names = sorted(f for f in os.listdir(folder) if f.endswith(".yaml"))
        self.assertIn("scaling.yaml", names)
        for name in names:
            path = os.path.join(folder, name)
            cfg = planmod.load_yaml(path)
            planmod.check_schema(cfg, path)
            p = planmod.build_plan(cfg, path)
            self.assertTrue(p.cells(), name)
        p = planmod.build_plan(planmod.load_yaml(os.path.join(folder, "scaling.yaml")),
                               os.path.join(folder, "scaling.yaml"))
        self.assertEqual(p.samples, [12500, 25000, 50000, 100000, 200000, 400000])
        self.assertEqual(p.threads, [1, 2])
        self.assertEqual(len(p.parts), 7)
        self.assertEqual(len(p.seeds), 3)


if __name__ == "__main__":
    unittest.main(verbosity=2)
