"""qmp for Python: feature-aware partitions of quad meshes into structured patches, B-spline
fitting, STEP/IGES export, suites on a Dask cluster (doc/python.md).

    import qmp
    V, F = qmp.read("part.obj")
    p = qmp.partition(V, F, method="fc")
    p.statistics.patches, p.face_patch, p.paths
    model = qmp.fit(V, F, p)
    model.to_step("part.step")
"""

from . import _qmp
from .errors import InvalidMeshError, MeshFileError, PartitionError
from .fit import Model, fit
from .partition import METHODS, Partition, Path, Stage, Statistics, partition, read
from .staged import MotorcycleGraph
from .view import view

_qmp._register_errors(InvalidMeshError, MeshFileError, PartitionError)

__all__ = [
    "METHODS",
    "InvalidMeshError",
    "MeshFileError",
    "Model",
    "MotorcycleGraph",
    "Partition",
    "PartitionError",
    "Path",
    "Stage",
    "Statistics",
    "batch",
    "fit",
    "partition",
    "read",
    "view",
]


def __getattr__(name):
    # qmp.batch imports dask only when it is used
    if name == "batch":
        import importlib

        return importlib.import_module(".batch", __name__)
    raise AttributeError(f"module 'qmp' has no attribute {name!r}")
