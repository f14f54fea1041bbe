"""ebcs.synthesize and ebcs.verify: the same driver and verifier as ebcs-synthesize and
ebcs-verify, called in this process."""
from __future__ import annotations

import os
import shutil
import tempfile

from . import _ebcs
from .results import Cage, make_result
from .shapes import Shape, shape

# Keyword arguments of synthesize() beyond the run's options (the CLI's flags, '_' for '-').
OPTIONS = tuple(sorted(_ebcs.synthesize_option_names()))


def _progress_callback(progress):
    """None, a callable (step, done, total), or True for a tqdm bar per step (Debian's
    python3-tqdm)."""
    if progress is None or progress is False:
        return None, None
    if callable(progress):
        return progress, None
    if progress is True:
        from tqdm import tqdm
        bars = {}

        def show(step, done, total):
            bar = bars.get(step)
            if bar is None or bar.total != total:
                if bar is not None:
                    bar.close()
                bar = bars[step] = tqdm(total=total, desc=step, leave=False,
                                        unit="" if total == 1 else " it")
            bar.n = done
            bar.refresh()
            if done >= total:
                bar.close()

        def close():
            for bar in bars.values():
                bar.close()
        return show, close
    raise TypeError("progress must be None, True or a callable (step, done, total)")


def _input_file(obj, role: str, folder: str) -> tuple[Shape, str]:
    """The shape and the file a run reads it from: a file given by path is used as is (the
    run records its path and hash, as the CLI would); any other shape is written to
    <folder>/<role>.wkt as canonical WKT (so equal shapes give equal input hashes)."""
    s = shape(obj, f"{role} file")
    if s.path is not None:
        return s, s.path
    path = os.path.join(folder, f"{role}.wkt")
    text = s.wkt + "\n"
    try:
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return s, path  # unchanged: the stage files made from it stay reusable
    except OSError:
        pass
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)
    return s, path


def synthesize(part, gripper, *, out=None, threads: int = 0, progress=None,
               verbose: bool = False, **options):
    """Synthesizes energy-bounded cages of `part` in `gripper` (each a Shape, WKT text, a file
    path, numpy arrays or a shapely geometry; see ebcs.shape).

    The options are ebcs-synthesize's, as keyword arguments with '_' for '-': mode ('gravity'
    or 'push'), direction, directions, angle_limit, center, angles, samples, seed, refine,
    refine_first_fraction, time_budget, force_bound, carve_cages, min_energy, engine, nu, eps,
    theta_scale_factor, theta_scale, depth_backend, radius_bound, rotation_center, force,
    filtration_files, lock. Left out (or None), each takes the CLI's default.

    out: the run folder (the files ebcs-synthesize writes there, reused by a later run the same
    way); None runs in a temporary folder that lives as long as the result. threads: worker
    threads (0: every core this process may use). progress: a callable (step, done, total), or
    True for a progress bar. verbose: print the run's notes on stderr.

    The GIL is released while it computes. Ctrl-C (KeyboardInterrupt) stops it within about a
    second; a folder it created is then removed. Bad input raises ebcs.InputError, options that
    do not fit ebcs.UsageError (both ValueError, with the CLI's messages); warnings are issued
    as ebcs.EbcsWarning. Returns an ebcs.Result."""
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        import difflib
        near = difflib.get_close_matches(unknown[0], OPTIONS, n=1)
        raise TypeError(f"synthesize() got an unexpected keyword argument '{unknown[0]}'" +
                        (f" (did you mean '{near[0]}'?)" if near else ""))
    folder = None
    if out is None:
        folder = tempfile.TemporaryDirectory(prefix="ebcs-run-")
        out_dir = folder.name
        created = []
    else:
        out_dir = os.fspath(out)
        created = _missing_folders(out_dir)
    callback, close = _progress_callback(progress)
    try:
        os.makedirs(out_dir, exist_ok=True)
        p, part_file = _input_file(part, "part", out_dir)
        g, gripper_file = _input_file(gripper, "gripper", out_dir)
        raw = _ebcs.synthesize(part_file, gripper_file, out_dir, options, callback, verbose,
                               threads)
        result = make_result(raw, p, g, folder)
    except BaseException:
        # Nothing of a failed or interrupted run stays where there was nothing before: the
        # folders it made go (a folder that existed keeps what it had; every stage file is
        # written atomically, so a rerun reuses those that were complete).
        if folder is not None:
            folder.cleanup()
        for d in created:
            shutil.rmtree(d, ignore_errors=True)
        raise
    finally:
        if close:
            close()
    return result


def _missing_folders(path: str) -> list:
    """The outermost folder of `path` that does not exist yet (what a run would create)."""
    path = os.path.abspath(path)
    top = None
    while not os.path.exists(path):
        top = path
        parent = os.path.dirname(path)
        if parent == path:
            break
        path = parent
    return [top] if top else []


def verify(run, *, planner: str | None = None, time_limit: float | None = None,
           cages: int = 0, seed: int = 1, merge: bool = True, threads: int = 0, progress=None,
           verbose: bool = False):
    """Proves an upper bound u+ per cage of a run (an ebcs.Result or a run folder) by a checked
    escape path, as ebcs-verify does: returns a list of dicts per verified cage (direction
    angle, cage rank, u- = escape_energy, u+ = escape_energy_upper, found, broken, planner,
    seconds). merge: add u+ to the run's summary.json and cages.csv (as ebcs-synthesize
    --verify does); a Result given is updated too. A broken bound (u+ < u-) raises
    ebcs.EbcsError after the files are written, naming the cage."""
    run_dir = run.out if hasattr(run, "out") else os.fspath(run)
    d = _ebcs.DEFAULTS
    callback, close = _progress_callback(progress)
    try:
        raw = _ebcs.verify(run_dir, planner or d["verify_planner"],
                           d["verify_time_limit"] if time_limit is None else time_limit, cages,
                           seed, merge, callback, verbose, threads)
    finally:
        if close:
            close()
    rows = []
    for direction in raw["directions"]:
        for c in direction["cages"]:
            rows.append(dict(c, angle_deg=direction["angle_deg"], cage_rank=c["cage_index"] + 1))
    if hasattr(run, "directions"):
        _attach_upper_bounds(run, rows)
        if merge:
            import json
            with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
                run.summary = json.load(f)
    if raw["broken"]:
        raise _ebcs.EbcsError("; ".join(raw["broken"]))
    return rows


def _attach_upper_bounds(result, rows):
    import dataclasses
    upper = {(r["angle_deg"], r["cage_rank"]): r["escape_energy_upper"] for r in rows}
    for d in result.directions:
        d.cages = [dataclasses.replace(c, escape_energy_upper=upper[(d.angle_deg, c.cage_rank)])
                   if (d.angle_deg, c.cage_rank) in upper else c for c in d.cages]


__all__ = ["synthesize", "verify", "OPTIONS", "Cage"]
