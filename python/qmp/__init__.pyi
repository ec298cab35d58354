# Type stubs of the package qmp (the docstrings are in the modules).
import os
from typing import Any, Dict, List, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import batch as batch

METHODS: Tuple[str, str, str, str]

PathLike = Union[str, os.PathLike]
MeshLike = Any  # (V, F) arrays, a meshio.Mesh of quads, or a path

class InvalidMeshError(ValueError):
    element: str
    index: int
    def __init__(self, message: str, element: str = ..., index: int = ...) -> None: ...

class MeshFileError(InvalidMeshError, OSError): ...
class PartitionError(RuntimeError): ...

class Path(NamedTuple):
    vertices: npt.NDArray[np.int64]
    kind: str
    end: str
    cost: float

class Statistics:
    patches: int
    t_junctions: int
    plus_junctions: int
    paths: int
    cut_paths: int
    traced_edges: int
    extraordinary_vertices: int
    cost: float
    feature_coverage: float
    feature_edges: int
    covered_feature_edges: int

class Stage(NamedTuple):
    name: str
    face_patch: npt.NDArray[np.int32]
    paths: List[Path]
    statistics: Statistics
    ms: float

class Partition:
    method: str
    parameters: Dict[str, Any]
    face_patch: npt.NDArray[np.int32]
    paths: List[Path]
    statistics: Statistics
    stages: List[Stage]
    feature_curves: List[Tuple[npt.NDArray[np.int64], str]]
    extraordinary_vertices: npt.NDArray[np.int64]
    feature_edges: npt.NDArray[np.int64]
    flips: Dict[str, int]
    removal: Optional[Dict[str, int]]
    timings_ms: Dict[str, float]
    ms: float
    mesh: Any
    @property
    def layout(self) -> Dict[str, Any]: ...
    def html(self) -> str: ...
    def _repr_html_(self) -> str: ...

class Model:
    partition: Partition
    surface: str
    deviation: Dict[str, Any]
    continuity: Dict[str, Any]
    number_of_surfaces: int
    ms: float
    def to_step(self, path: PathLike) -> Optional[Dict[str, Any]]: ...
    def to_iges(self, path: PathLike) -> Optional[Dict[str, Any]]: ...
    def html(self) -> str: ...
    def _repr_html_(self) -> str: ...

def read(path: PathLike) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]: ...
def partition(
    V: Union[npt.ArrayLike, MeshLike],
    F: Optional[npt.ArrayLike] = ...,
    *,
    method: str = "fc",
    alpha: float = 0.4,
    epsilon: float = 1.0,
    rho: float = 0.4,
    min_speed: float = 0.01,
    flip_search: str = "greedy",
    random_seed: int = 0,
    number_of_iterations: Optional[int] = None,
    feature_length: float = 0.1,
    tagging_distance: float = 0.02,
    tau: Optional[int] = None,
    tagging: bool = True,
    remove_flat_paths: bool = True,
    eta: float = 0.0,
    smoothness: bool = True,
    smooth_angle: float = ...,
    stages: bool = False,
) -> Partition: ...
def fit(
    *mesh_and_partition: Any,
    surface: str = "watertight",
    feature_angle: float = 0.4,
    samples_per_quad: int = 8,
    samples_per_edge: int = 8,
) -> Model: ...
def view(result: Union[Partition, Model], path: Optional[PathLike] = None) -> str: ...

class MotorcycleGraph:
    def __init__(self, V: Union[npt.ArrayLike, MeshLike], F: Optional[npt.ArrayLike] = ...) -> None: ...
    def add_extraordinary_seeds(self) -> int: ...
    def add_feature_curves(
        self, *, rho: float = 0.4, feature_length: float = 0.1, tagging_distance: float = 0.02,
        tau: Optional[int] = None, tagging: bool = True,
    ) -> int: ...
    def trace(self, *, speed_control: bool = True, min_speed: float = 0.01) -> None: ...
    def cut_non_disk_regions(self) -> int: ...
    def flip_paths(
        self, *, alpha: float = 0.4, epsilon: float = 1.0, flip_search: str = "greedy", random_seed: int = 0,
        number_of_iterations: Optional[int] = None,
    ) -> Dict[str, Any]: ...
    def remove_flat_paths(
        self, *, alpha: float = 0.4, epsilon: float = 1.0, eta: float = 0.0, smoothness: bool = True,
        smooth_angle: float = ...,
    ) -> Dict[str, Any]: ...
    def clear_paths(self) -> None: ...
    @property
    def number_of_paths(self) -> int: ...
    def partition(self, *, alpha: float = 0.4, epsilon: float = 1.0, rho: float = 0.4) -> Partition: ...
