"""The stage files of a run folder (docs/formats.md), read by the library's own C++ readers:
each checks the file's format name, its version, its checksums and its completeness marker,
and refuses a foreign, newer, damaged or unfinished file with ebcs.InputError naming it. Every
Python reader of a stage file in ebcs (the renderer included) goes through these."""
from __future__ import annotations

import os

from . import _ebcs


def read_samples(path) -> dict:
    """samples.h5: arrays x, y, theta (radians), depth, radius, attempt, round; parameters,
    geometry, box, content_sha256."""
    return _ebcs.read_samples(os.fspath(path))


def read_complex(path) -> dict:
    """complex.h5: vertex_position (n, 3), vertex_radius, edges, triangles, tetrahedra (with
    their periodic shifts), the *_in_alpha flags, geometry, parameters, content_sha256."""
    return _ebcs.read_complex(os.fspath(path))


def read_filtration(path) -> dict:
    """filtration-k.h5: per direction angle_deg, force, value[dim] and order."""
    return _ebcs.read_filtration(os.fspath(path))


def read_cages(path) -> dict:
    """cages-k.h5: per direction the diagram (birth, death, status, birth_triangle,
    death_tetrahedron) and the ranked cages."""
    return _ebcs.read_cages(os.fspath(path))


def read_verify(path) -> dict:
    """verify.h5: per direction the verified cages with u+ and their escape paths."""
    return _ebcs.read_verify(os.fspath(path))


READERS = {"samples": read_samples, "complex": read_complex, "filtration": read_filtration,
           "cages": read_cages, "verify": read_verify}


def read_stage_file(path) -> dict:
    """Any stage file, by its name (samples.h5, complex.h5, filtration-k.h5, cages-k.h5,
    verify.h5)."""
    name = os.path.basename(os.fspath(path))
    kind = name.split(".")[0].split("-")[0]
    if kind not in READERS:
        raise _ebcs.InputError(f"{path}: not a stage file name (samples.h5, complex.h5, "
                               "filtration-<k>.h5, cages-<k>.h5, verify.h5)")
    return READERS[kind](path)
