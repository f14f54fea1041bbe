"""The sweep config, checked and expanded into the grid of jobs.

One owner for what a sweep config means: ebcs-sweep calls it to refuse a bad config before
any job runs, and the Snakefile calls it to build the DAG, so both read the config the same
way. Paths in the config are relative to the config file's folder.
"""
from __future__ import annotations

import glob
import itertools
import math
import os
from dataclasses import dataclass, field

# The C++ core's rules (the push angles, the planners, the memory of a job) come from the C++
# through the Python package, never from a copy here (ebcs-sweep puts it on the path).
import ebcs


# The structure (keys, types, ranges, choices) is the schema's (schema.py): build_plan checks
# it first, so what follows reads only meaning.
from .schema import ConfigError, check_schema, near, schema_path  # noqa: F401 (ebcs-sweep, Snakefile)


# ebcs-synthesize options (long names) that a sweep may set under `options:`, and the stage
# they belong to: the sample job takes the sampling ones, a direction job (filtration and
# persistence) those of every stage but the summary, and the summary job all of them (each
# of the last two runs ebcs-synthesize).
STAGE_OF_OPTION = {
    "nu": "sample",
    "eps": "sample",
    "theta-scale-factor": "sample",
    "theta-scale": "sample",
    "depth-backend": "sample",
    "radius-bound": "sample",
    "rotation-center": "sample",
    "force-bound": "filtration",
    "carve-cages": "filtration",
    "engine": "persistence",
    "min-energy": "persistence",
    "top": "summary",
}
# Adaptive refinement (options `refine`, `refine-first-fraction`; Plan.refine): refined samples
# depend on the directions they were refined for, so a refined sweep samples and triangulates
# once per cell (rule `refined`: one ebcs-synthesize run) instead of once per (part, gripper,
# samples, seed).
# Options that the sweep's own keys decide; naming them under `options:` is an error.
SWEEP_OWNED = {
    "part": "parts", "gripper": "grippers", "out": "the --out of ebcs-sweep",
    "samples": "samples", "seed": "seeds", "threads": "threads", "mode": "direction_sets",
    "direction": "direction_sets", "directions": "direction_sets",
    "angle-limit": "direction_sets", "center": "direction_sets", "angles": "direction_sets",
    "force": "(nothing: the workflow decides what to redo)", "quiet": "(nothing)",
    "config": "(nothing)",
}
# ebcs-gripper's parameters per generator (its flags, with '_' for '-').
GENERATOR_PARAMS = {
    "parallel-jaw": {"jaw_width", "jaw_height", "opening"},
    "discs": {"radius", "centers", "centres", "ring", "ring_radius", "phase", "segments"},
}
GRID_KEYS = ("parts", "grippers", "direction_sets")
DEFAULT_THREADS = 2
# Job sizing (`job_size: auto|stage|run`). A `run` job computes a whole run (part x gripper x
# samples x seed x threads: sampling, triangulation, every direction of every set, every cell
# summary) in one ebcs-synthesize --cells process (ebcs_sweep/run_job.py); stage jobs are
# the stage-wise DAG (a sample, a triangulate and a job per distinct direction, then the cell
# summaries). Measured (2 cores, --jobs 2, 3 direction sets: docs/design.md, "Sweeps: jobs
# sized to the work"), run jobs take 0.36-0.66x the stage jobs' wall time at 20k-200k samples,
# even for a single run at 200k (its directions run side by side in the one process): the
# stage jobs pay process starts and the complex written once and read once per direction.
# So `auto` is run jobs everywhere, except on a cluster (ebcs-sweep --profile) from
# CLUSTER_STAGE_JOBS_FROM samples on, where the stage DAG spreads one large run's directions
# over several nodes. A stage DAG also redoes only new directions after a config change.
CLUSTER_STAGE_JOBS_FROM = 200_000
# On a cluster, the cells one submitted job holds when the config sets no cells_per_job and
# every run is small (whole runs are packed up to it; otherwise a run is a job of its own).
DEFAULT_CLUSTER_CELLS_PER_JOB = 50
# Threads of a cell when the config gives none: small cells (under SMALL_CELL_SAMPLES) one
# thread each, jobs side by side filling the cores; large ones DEFAULT_THREADS. By samples
# only, so that a cell's folder (t<threads>) names the same cell on every machine.
SMALL_CELL_THREADS = 1
SMALL_CELL_SAMPLES = 50_000
# Memory a stage job asks for: a fixed base plus this much per kept sample, by the C++'s rule
# (ebcs.stage_job_mem_mb, common/util/resources.h, where the measurements behind it are).
DEFAULT_MEM_MB_PER_SAMPLE = ebcs.DEFAULTS["stage_job_mb_per_sample"]


def number_text(v: float) -> str:
    """The shortest text that reads back as the same double ('90', '67.5', '-30')."""
    t = repr(float(v))
    return t[:-2] if t.endswith(".0") else t


def push_angles(directions: int, angle_limit: float, center: float) -> list[float]:
    """The directions ebcs-synthesize uses for --directions/--angle-limit/--center: its own
    arithmetic (synthesis_angles), so that both name the very same doubles."""
    return ebcs.push_angles(directions, angle_limit, center)


@dataclass
class Gripper:
    name: str
    path: str | None = None            # a file given in the config (absolute)
    generator: str | None = None       # or ebcs-gripper's subcommand ...
    args: list[str] = field(default_factory=list)  # ... and its flags
    display: str = ""                  # as written in the config (for summaries)


@dataclass
class DirectionSet:
    name: str
    mode: str
    angles: list[float]
    synth_args: list[str]   # how ebcs-synthesize is told the same directions


@dataclass
class Plan:
    name: str
    config_file: str
    config_dir: str
    parts: dict           # name -> absolute path
    part_display: dict    # name -> as written (relative to the config file)
    grippers: dict        # name -> Gripper
    sets: dict            # name -> DirectionSet (config order)
    samples: list
    seeds: list
    threads: list
    options: dict         # long name -> text
    keep_intermediates: bool
    render: bool
    verify: dict | None   # {planner, time_limit, cages} or None: ebcs-verify per cell
    cells_per_job: int
    mem_mb_per_sample: float
    # The config's grids, each (parts, grippers, sets) by name: the cells are the union of
    # their products (one grid, the top-level keys, when the config has no `grids:`).
    grids: list = field(default_factory=list)
    refine: int = 0                              # options.refine: rounds (0: uniform)
    job_size: str = "auto"                       # auto | stage | run (see above)
    cluster: bool = False                        # on a cluster (ebcs-sweep --profile)
    # Memos of sets_of and runs (a 10,000-cell plan asks them for every job).
    _sets_memo: dict = field(default_factory=dict, repr=False, compare=False)
    _runs_memo: list | None = field(default=None, repr=False, compare=False)
    threads_given: bool = True                   # `threads` in the config (else by size)
    time_limit_min: int | None = None            # a job's time limit (minutes; else estimated)
    refine_first_fraction: str | None = None     # options.refine-first-fraction, as text

    # --- the grid -------------------------------------------------------------------------
    def sets_of(self, part: str, gripper: str) -> list[str]:
        """The direction sets a (part, gripper) pair is run in, in config order."""
        if (part, gripper) not in self._sets_memo:
            self._sets_memo[(part, gripper)] = self._sets_of_uncached(part, gripper)
        return self._sets_memo[(part, gripper)]

    def _sets_of_uncached(self, part: str, gripper: str) -> list[str]:
        wanted = set()
        for parts, grippers, sets in self.grids:
            if part in parts and gripper in grippers:
                wanted.update(sets)
        return [s for s in self.sets if s in wanted]

    def run_sized(self, samples: int) -> bool:
        """Whether a run of this many samples is one `run` job (else stage jobs). Refined
        sweeps have their own per-cell jobs (rule `refined`)."""
        if self.refine:
            return False
        if self.job_size == "auto":
            return not (self.cluster and samples >= CLUSTER_STAGE_JOBS_FROM)
        return self.job_size == "run"

    def threads_for(self, samples: int) -> list:
        """The thread counts of the runs of this many samples: the config's, or by size."""
        if self.threads_given:
            return self.threads
        return [SMALL_CELL_THREADS if samples < SMALL_CELL_SAMPLES else DEFAULT_THREADS]

    def runs(self):
        """(part, gripper, samples, seed, threads): one sample + triangulate each."""
        if self._runs_memo is None:
            self._runs_memo = [(p, g, n, seed, t)
                               for p in sorted(self.parts) for g in sorted(self.grippers)
                               if self.sets_of(p, g)
                               for n in self.samples for seed in self.seeds
                               for t in self.threads_for(n)]
        return self._runs_memo

    def cells(self):
        """(part, gripper, set, samples, seed, threads): one summary each."""
        return [(p, g, s, n, seed, t) for (p, g, n, seed, t) in self.runs()
                for s in self.sets_of(p, g)]

    @staticmethod
    def run_dir(part, gripper, samples, seed, threads) -> str:
        return f"work/{part}/{gripper}/s{samples}-seed{seed}-t{threads}"

    @staticmethod
    def cell_dir(part, gripper, dset, samples, seed, threads) -> str:
        return f"cells/{part}/{gripper}/{dset}/s{samples}-seed{seed}-t{threads}"

    def angle_keys(self, dset: str) -> list[str]:
        return ["a" + number_text(a) for a in self.sets[dset].angles]

    def akey_modes(self, akey: str, part: str, gripper: str) -> list[str]:
        """The modes whose persistence direction `akey` needs in a (part, gripper) run: those
        of the run's sets that have it."""
        return sorted({self.sets[name].mode for name in self.sets_of(part, gripper)
                       if akey in self.angle_keys(name)})

    def options_of(self, *stages: str) -> list[str]:
        """The config's options that belong to these stages (all of them with none named),
        as ebcs-synthesize flags in key order."""
        out = []
        for k, v in sorted(self.options.items()):
            if not stages or STAGE_OF_OPTION[k] in stages:
                out += [f"--{k}", v]
        return out

    def stage_options(self, stage: str) -> list[str]:
        return self.options_of(stage)

    def direction_options(self) -> list[str]:
        """What a direction job's ebcs-synthesize needs: the options of sampling (to reuse the
        run's samples and complex), filtration and persistence; not the summary's."""
        return self.options_of("sample", "filtration", "persistence")

    def synthesize_options(self) -> list[str]:
        return self.options_of()

    def refine_args(self) -> list[str]:
        """How ebcs-synthesize is told the cells' sampling: --refine 0 (uniform, the stage
        jobs' ebcs-sample) or the config's rounds and first fraction."""
        a = ["--refine", str(self.refine)]
        if self.refine and self.refine_first_fraction is not None:
            a += ["--refine-first-fraction", self.refine_first_fraction]
        return a

    def gripper_path(self, name: str) -> str:
        g = self.grippers[name]
        return g.path if g.path else f"grippers/{name}.wkt"

    def mem_mb(self, samples: int) -> int:
        return int(ebcs.stage_job_mem_mb(samples, self.mem_mb_per_sample))

    def run_mem_mb(self, samples: int, threads: int, directions: int) -> int:
        """A run job computes up to `threads` directions side by side, each with its own order
        and persistence state beside the one complex: one stage job's memory per direction at
        once, and never less than ebcs-synthesize's own estimate of the run
        (ebcs.synthesize_peak_bytes), which it checks against the job's memory limit."""
        parallel = max(1, min(threads, directions))
        estimate = -(-ebcs.synthesize_peak_bytes(samples, parallel) // 1_000_000)
        return int(max(self.mem_mb(samples) * parallel, estimate))


def _stem(path: str) -> str:
    base = os.path.basename(path)
    return base.rsplit(".", 1)[0] if "." in base else base


def _expand_paths(where: str, entry: str, config_dir: str, kind: str) -> list[str]:
    full = entry if os.path.isabs(entry) else os.path.join(config_dir, entry)
    if any(ch in entry for ch in "*?["):
        found = sorted(p for p in glob.glob(full) if os.path.isfile(p))
        if not found:
            raise ConfigError(f"{where}: the pattern '{entry}' matches no {kind} file")
        return [os.path.abspath(p) for p in found]
    if not os.path.exists(full):
        raise ConfigError(f"{where}: {kind} file '{entry}' not found (looked for {full})")
    if not os.path.isfile(full):
        raise ConfigError(f"{where}: {kind} '{entry}' is not a regular file")
    return [os.path.abspath(full)]


def _num(where, v, what):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ConfigError(f"{where}: {what} must be a finite number, not {v!r}")
    return float(v)


def _option_text(where, key, v):
    if isinstance(v, bool):
        raise ConfigError(f"{where}: options.{key} takes a value, not true/false")
    if isinstance(v, list):
        if key != "rotation-center" or len(v) != 2:
            raise ConfigError(f"{where}: options.{key} takes one value, not a list")
        return ",".join(number_text(_num(where, x, f"options.{key}")) for x in v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ConfigError(f"{where}: options.{key} must be finite")
        return number_text(v)
    return str(v)


def _as_list(v):
    return v if isinstance(v, list) else [v]


def build_plan(config: dict, config_file: str, config_dir: str | None = None) -> Plan:
    """Checks `config` (already parsed YAML) against the schema, then what it means, and
    expands it. Raises ConfigError."""
    where = config_file
    check_schema(config, config_file)
    cdir = os.path.abspath(config_dir or config.get("config_dir") or os.path.dirname(config_file) or ".")
    r = _GridReader(where, cdir)
    grids = r.grids(config)
    sets = dict(sorted(r.sets.items(), key=lambda kv: _first_index(kv[0], grids)))
    # Whole numbers in range, each once: the schema's.
    samples = _as_list(config["samples"])
    seeds = _as_list(config.get("seeds", [1]))
    threads = _as_list(config.get("threads", [DEFAULT_THREADS]))
    tlim, job_size = config.get("time_limit_min"), config.get("job_size", "auto")
    options, refine, first_fraction = _synthesize_options(config, where)
    keep, render = config.get("keep_intermediates", False), config.get("render", True)
    verify = _verify(config, where)
    cpj = config.get("cells_per_job", 1)
    mps = _num(where, config.get("mem_mb_per_sample", DEFAULT_MEM_MB_PER_SAMPLE), "mem_mb_per_sample")
    return Plan(name=str(config["name"]), config_file=os.path.abspath(config_file), config_dir=cdir,
                parts=r.parts, part_display=r.part_display, grippers=r.grippers, sets=sets,
                samples=samples, seeds=seeds, threads=threads, options=options,
                keep_intermediates=keep, render=render, verify=verify,
                cells_per_job=cpj, mem_mb_per_sample=mps, grids=grids, refine=refine,
                refine_first_fraction=first_fraction, job_size=job_size,
                threads_given="threads" in config, time_limit_min=tlim,
                # --config cluster=true arrives as text
                cluster=str(config.get("cluster", False)).lower() in ("1", "true", "yes"))


class _GridReader:
    """The grids of a config: parts, grippers and direction sets, by name over all grids. A
    name used in two grids must mean the same thing in both (it is one folder of the output)."""

    def __init__(self, where, cdir):
        self.where, self.cdir = where, cdir
        self.parts, self.part_display, self.grippers, self.sets = {}, {}, {}, {}

    def grids(self, config):
        """[(part names, gripper names, set names), ...]: `grids: [{parts, grippers,
        direction_sets}, ...]`, or the top-level keys as one grid."""
        where = self.where
        if "grids" in config:
            for k in GRID_KEYS:
                if k in config:
                    raise ConfigError(f"{where}: '{k}' cannot be given together with 'grids' "
                                      f"(give each grid its own '{k}')")
            raw_grids = config["grids"]
        else:
            raw_grids = [{k: config[k] for k in GRID_KEYS}]
        grids = []
        for i, g in enumerate(raw_grids):
            w = f"{where}: grids[{i}]" if "grids" in config else where
            grids.append((self.grid_parts(w, g["parts"]), self.grid_grippers(w, g["grippers"]),
                          self.grid_sets(w, g["direction_sets"])))
        return grids

    def grid_parts(self, where, entries):
        names = []
        for i, entry in enumerate(entries):
            for p in _expand_paths(f"{where}: parts[{i}]", entry, self.cdir, "part"):
                name = _stem(p)
                if name in self.parts and self.parts[name] != p:
                    raise ConfigError(f"{where}: parts[{i}]: two parts are named '{name}' "
                                      f"({self.parts[name]} and {p}); rename one")
                self.parts[name] = p
                self.part_display[name] = os.path.relpath(p, self.cdir) if not os.path.isabs(entry) else p
                names.append(name)
        return names

    def grid_grippers(self, where, entries):
        names = []

        def add_gripper(i, g):
            old = self.grippers.get(g.name)
            if g.name in names or (old and (old.path, old.generator, old.args) !=
                                   (g.path, g.generator, g.args)):
                raise ConfigError(f"{where}: grippers[{i}]: two grippers are named '{g.name}'; "
                                  "give one a `name:`")
            self.grippers.setdefault(g.name, g)
            names.append(g.name)

        for i, entry in enumerate(entries):
            for g in self.gripper_entry(where, i, entry):
                add_gripper(i, g)
        return names

    def gripper_entry(self, where, i, entry):
        """The grippers of one entry: the files a name or glob matches, or every combination of
        a generator's parameter lists."""
        if isinstance(entry, str):
            return [Gripper(name=_stem(p), path=p,
                            display=os.path.relpath(p, self.cdir) if not os.path.isabs(entry) else p)
                    for p in _expand_paths(f"{where}: grippers[{i}]", entry, self.cdir, "gripper")]
        gen = entry["generator"]
        params = {k: v for k, v in entry.items() if k not in ("generator", "name")}
        for k in params:
            if k not in GENERATOR_PARAMS[gen]:
                raise ConfigError(f"{where}: grippers[{i}]: '{k}' is not a parameter of the "
                                  f"{gen} generator{near(k, GENERATOR_PARAMS[gen])} "
                                  f"(its parameters: {', '.join(sorted(GENERATOR_PARAMS[gen]))})")
        keys = list(params)
        values = []
        for k in keys:
            vs = _as_list(params[k])
            if not vs:
                raise ConfigError(f"{where}: grippers[{i}].{k}: an empty list")
            for v in vs:
                if k in ("centers", "centres"):
                    if not isinstance(v, str):
                        raise ConfigError(f"{where}: grippers[{i}].{k}: a text \"x1,y1;x2,y2\"")
                else:
                    _num(f"{where}: grippers[{i}]", v, k)
            values.append(vs)
        combos = list(itertools.product(*values))
        out = []
        for combo in combos:
            args, tags = [gen], []
            for k, v in zip(keys, combo):
                text = v if isinstance(v, str) else number_text(v)
                args += ["--" + k.replace("_", "-"), text]
                tags.append(f"{k}{text}".replace(";", "_").replace(",", "_"))
            base = entry.get("name") or "-".join([gen] + tags)
            name = base if len(combos) == 1 or "name" not in entry else base + "-" + "-".join(tags)
            out.append(Gripper(name=name, generator=gen, args=args, display=f"grippers/{name}.wkt"))
        return out

    def grid_sets(self, where, dsets):
        names = []
        for i, ds in enumerate(dsets):
            names.append(self.grid_set(where, i, ds, names))
        return names

    def grid_set(self, where, i, ds, names):
        w = f"{where}: direction_sets[{i}]"
        name, mode = ds["name"], ds["mode"]
        if name in names:
            raise ConfigError(f"{w}: two direction sets are named '{name}'")
        w = f"{where}: direction_sets[{i}] ('{name}')"
        new = _gravity_set(w, name, ds) if mode == "gravity" else _push_set(w, name, ds)
        old = self.sets.pop(name, None)
        if old is not None and (old.mode, old.angles) != (new.mode, new.angles):
            raise ConfigError(f"{w}: two direction sets are named '{name}' (another grid "
                              "has a different one); rename one")
        self.sets[name] = old if old is not None else new
        return name


def _gravity_set(w, name, ds):
    for k in ds:
        if k not in ("name", "mode", "direction"):
            raise ConfigError(f"{w}: '{k}' does not fit mode gravity (gravity has one "
                              "'direction'; use one set per gravity angle)")
    a = _num(w, ds.get("direction", ebcs.DEFAULTS["direction"]), "direction")
    return DirectionSet(name, "gravity", [a], ["--mode", "gravity", "--direction", number_text(a)])


def _push_set(w, name, ds):
    if "direction" in ds:
        raise ConfigError(f"{w}: 'direction' does not fit mode push (use 'angles', or "
                          "'directions', 'angle_limit' and 'center')")
    if "angles" in ds:
        for k in ("directions", "angle_limit", "center"):
            if k in ds:
                raise ConfigError(f"{w}: 'angles' cannot be given together with '{k}'")
        angles = [_num(w, a, "each angle") for a in ds["angles"]]
        if len(set(angles)) != len(angles):
            raise ConfigError(f"{w}: angles lists a direction twice")
        return DirectionSet(name, "push", angles, [
            "--mode", "push", "--angles", ",".join(number_text(a) for a in angles)])
    m = ds.get("directions", ebcs.DEFAULTS["directions"])
    lim = _num(w, ds.get("angle_limit", ebcs.DEFAULTS["angle_limit"]), "angle_limit")
    if m > 1 and lim == 0:
        raise ConfigError(f"{w}: {m} directions over angle_limit 0 are all the same direction")
    c = _num(w, ds.get("center", ebcs.DEFAULTS["center"]), "center")
    return DirectionSet(name, "push", push_angles(m, lim, c), [
        "--mode", "push", "--directions", str(m), "--angle-limit", number_text(lim),
        "--center", number_text(c)])


def _synthesize_options(config, where):
    """`options:` as (the ebcs-synthesize options a sweep may set, as text; refine rounds;
    the refine first fraction as text or None)."""
    options = {}
    raw = config.get("options") or {}
    refine, first_fraction = 0, None
    for k, v in raw.items():
        key = str(k).lstrip("-")
        if key == "refine":
            if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= 64:
                raise ConfigError(f"{where}: options.refine must be a whole number from 0 to 64 "
                                  f"(refinement rounds; 0: uniform), not {v!r}")
            refine = v
            continue
        if key == "time-budget":
            raise ConfigError(f"{where}: options.time-budget cannot be used in a sweep: it would "
                              "make the results depend on the machine and its load (give "
                              "options.refine rounds instead)")
        if key == "refine-first-fraction":
            f = _num(where, v, "options.refine-first-fraction")
            if not 0 < f <= 1:
                raise ConfigError(f"{where}: options.refine-first-fraction must be in (0, 1], "
                                  f"not {number_text(f)}")
            first_fraction = number_text(f)
            continue
        if key in SWEEP_OWNED:
            raise ConfigError(f"{where}: options.{key} is set by the sweep itself "
                              f"(use {SWEEP_OWNED[key]})")
        if key not in STAGE_OF_OPTION:
            raise ConfigError(f"{where}: options.{key} is not an ebcs-synthesize option a sweep "
                              f"can set{near(key, STAGE_OF_OPTION)}")
        options[key] = _option_text(where, key, v)
    if first_fraction is not None and refine == 0:
        raise ConfigError(f"{where}: options.refine-first-fraction needs options.refine >= 1 "
                          "(the sweep samples uniformly otherwise)")
    return options, refine, first_fraction


def _verify(config, where):
    """`verify:` as {planner, time_limit, cages}, or None (no ebcs-verify per cell)."""
    verify = config.get("verify", False)
    if verify is True:
        verify = {}
    if verify is False or verify is None:
        return None
    planner = verify.get("planner", ebcs.DEFAULTS["verify_planner"])
    tl = _num(where, verify.get("time_limit", 5), "verify.time_limit")
    cages = verify.get("cages", 1)
    return {"planner": planner, "time_limit": tl, "cages": cages}


def _first_index(set_name, grids):
    k = 0
    for _, _, sets in grids:
        for s in sets:
            if s == set_name:
                return k
            k += 1
    return k


def load_yaml(path: str):
    import yaml
    if not os.path.exists(path):
        raise ConfigError(f"{path}: sweep config not found")
    if not os.path.isfile(path):
        raise ConfigError(f"{path}: not a regular file")
    try:
        with open(path, encoding="utf-8-sig") as f:
            return yaml.safe_load(f)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        at = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        raise ConfigError(f"{path}: not valid YAML{at}: {getattr(e, 'problem', e)}") from None


