"""ebcs: energy-bounded caging grasps of planar parts (docs/python.md).

    import ebcs, shapely.geometry as sg
    part = sg.Polygon([(0, 0), (4, 0), (4, 1), (0, 1)])
    result = ebcs.synthesize(part, "examples/parallel_jaw_fig5.wkt", samples=20000)
    print(result.best)          # the best cage: pose and certified escape energy

Every escape energy is a provable lower bound on the true one. See help(ebcs.synthesize).
"""
from ._ebcs import (EXIT_CODES, FORMATS, PAIR_STATUS, VERIFY_PLANNERS, DEFAULTS, EbcsError,
                    EbcsWarning, InputError, UsageError, __version__, push_angles,
                    sample_stage_peak_bytes, stage_job_mem_mb, synthesize_peak_bytes)
from . import grippers
from .api import OPTIONS, synthesize, verify
from .results import CAGE_FIELDS, Cage, Direction, Result
from .shapes import Shape, shape
from .stage_files import (read_cages, read_complex, read_filtration, read_samples,
                          read_stage_file, read_verify)

# The errors and the warning are ebcs's, wherever they are defined.
for _cls in (EbcsError, InputError, UsageError, EbcsWarning):
    _cls.__module__ = "ebcs"
del _cls

__all__ = ["synthesize", "verify", "grippers", "Shape", "shape", "Result", "Direction", "Cage",
           "CAGE_FIELDS", "OPTIONS", "InputError", "UsageError", "EbcsError", "EbcsWarning",
           "read_samples", "read_complex", "read_filtration", "read_cages", "read_verify",
           "read_stage_file", "PAIR_STATUS", "VERIFY_PLANNERS", "FORMATS", "EXIT_CODES",
           "DEFAULTS", "push_angles", "synthesize_peak_bytes", "sample_stage_peak_bytes",
           "stage_job_mem_mb", "__version__"]
