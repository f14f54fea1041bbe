# Type stubs of the ebcs package (docs/python.md).
import os
from typing import Any, Callable, Iterable, Optional, Sequence, Union

import numpy as np

__version__: str
PAIR_STATUS: dict[int, str]
VERIFY_PLANNERS: tuple[str, ...]
FORMATS: dict[str, tuple[str, int]]
EXIT_CODES: dict[str, int]
DEFAULTS: dict[str, Any]
OPTIONS: tuple[str, ...]
CAGE_FIELDS: tuple[tuple[str, str], ...]

class EbcsError(RuntimeError): ...
class InputError(ValueError): ...
class UsageError(ValueError): ...
class EbcsWarning(UserWarning): ...

ShapeLike = Union["Shape", str, os.PathLike, np.ndarray, tuple, Any]
Progress = Union[None, bool, Callable[[str, int, int], Any]]

class Shape:
    source: str
    path: Optional[str]
    @classmethod
    def from_wkt(cls, text: str, source: str = ...) -> Shape: ...
    @classmethod
    def from_file(cls, path: Union[str, os.PathLike], kind: str = ...) -> Shape: ...
    @classmethod
    def from_arrays(cls, exterior: Any, holes: Iterable[Any] = ..., source: str = ...) -> Shape: ...
    @classmethod
    def from_polygons(cls, polygons: Iterable[tuple[Any, Iterable[Any]]], source: str = ...) -> Shape: ...
    @classmethod
    def from_geo(cls, obj: Any, source: Optional[str] = ...) -> Shape: ...
    @property
    def wkt(self) -> str: ...
    @property
    def sha256(self) -> str: ...
    @property
    def polygons(self) -> list[tuple[np.ndarray, list[np.ndarray]]]: ...
    @property
    def bounds(self) -> tuple[float, float, float, float]: ...
    @property
    def __geo_interface__(self) -> dict: ...

def shape(obj: ShapeLike, kind: str = ...) -> Shape: ...

class Cage:
    direction_rank: int
    angle_deg: float
    cage_rank: int
    x: float
    y: float
    theta_deg: float
    escape_energy: float
    paper_energy: float
    void_tetrahedra: int
    void_volume: float
    potential: float
    reachable: bool
    escape_level: float
    escape_energy_upper: Optional[float]
    @property
    def pose(self) -> tuple[float, float, float]: ...
    def as_dict(self) -> dict[str, Any]: ...

class Direction:
    angle_deg: float
    rank: int
    cages: list[Cage]
    birth: np.ndarray
    death: np.ndarray
    status: np.ndarray
    zero_persistence_pairs: int
    pruned_cages: int
    best_pruned_energy: float
    @property
    def best(self) -> Optional[Cage]: ...

class Result:
    part: Shape
    gripper: Shape
    directions: list[Direction]
    summary: dict[str, Any]
    csv: str
    out: str
    table: str
    warnings: list[str]
    timings: dict[str, float]
    @property
    def cages(self) -> list[Cage]: ...
    @property
    def best(self) -> Optional[Cage]: ...
    def records(self) -> list[dict[str, Any]]: ...
    def cages_array(self) -> np.ndarray: ...
    def plot(self, ax: Any = ..., cage: Optional[Cage] = ..., **style: Any) -> Any: ...
    def _repr_svg_(self) -> str: ...

def synthesize(part: ShapeLike, gripper: ShapeLike, *, out: Union[None, str, os.PathLike] = ...,
               threads: int = ..., progress: Progress = ..., verbose: bool = ...,
               mode: Optional[str] = ..., direction: Optional[float] = ...,
               directions: Optional[int] = ..., angle_limit: Optional[float] = ...,
               center: Optional[float] = ..., angles: Optional[Sequence[float]] = ...,
               samples: Optional[int] = ..., seed: Optional[int] = ..., refine: Optional[int] = ...,
               refine_first_fraction: Optional[float] = ..., time_budget: Optional[float] = ...,
               force_bound: Optional[float] = ..., carve_cages: Optional[int] = ...,
               min_energy: Optional[float] = ..., engine: Optional[str] = ...,
               nu: Optional[float] = ..., eps: Optional[float] = ...,
               theta_scale_factor: Optional[float] = ..., theta_scale: Optional[float] = ...,
               depth_backend: Optional[str] = ..., radius_bound: Optional[str] = ...,
               rotation_center: Optional[Sequence[float]] = ..., force: Optional[bool] = ...,
               filtration_files: Optional[bool] = ..., lock: Optional[str] = ...) -> Result: ...

def verify(run: Union[Result, str, os.PathLike], *, planner: Optional[str] = ...,
           time_limit: Optional[float] = ..., cages: int = ..., seed: int = ...,
           merge: bool = ..., threads: int = ..., progress: Progress = ...,
           verbose: bool = ...) -> list[dict[str, Any]]: ...

def read_samples(path: Union[str, os.PathLike]) -> dict[str, Any]: ...
def read_complex(path: Union[str, os.PathLike]) -> dict[str, Any]: ...
def read_filtration(path: Union[str, os.PathLike]) -> dict[str, Any]: ...
def read_cages(path: Union[str, os.PathLike]) -> dict[str, Any]: ...
def read_verify(path: Union[str, os.PathLike]) -> dict[str, Any]: ...
def read_stage_file(path: Union[str, os.PathLike]) -> dict[str, Any]: ...

class grippers:  # the module ebcs.grippers
    @staticmethod
    def parallel_jaw(jaw_width: float, jaw_height: float, opening: float) -> Shape: ...
    @staticmethod
    def disc_fingers(radius: float, centres: Optional[Iterable[tuple[float, float]]] = ..., *,
                     ring: Optional[int] = ..., ring_radius: Optional[float] = ...,
                     phase: float = ..., segments: int = ...) -> Shape: ...

def push_angles(directions: int, angle_limit: float, center: float) -> list[float]: ...
def synthesize_peak_bytes(samples: int, parallel_directions: int = ...) -> int: ...
def sample_stage_peak_bytes(samples: int) -> int: ...
def stage_job_mem_mb(samples: int, mb_per_sample: float = ...) -> int: ...
