"""Turning what the user passes (arrays, a meshio.Mesh, a path) into the library's mesh."""

import os

import numpy as np

from . import _qmp
from .errors import InvalidMeshError

_INDEX_DTYPES = (np.int32, np.int64)


def _vertices(V):
    V = np.asarray(V)
    if V.ndim != 2 or V.shape[1] != 3:
        raise InvalidMeshError(f"V must be an (n, 3) array of vertex coordinates, not an array of shape {V.shape}")
    if V.dtype.kind not in "fiu":
        raise InvalidMeshError(f"V must hold numbers (float64), not dtype {V.dtype}")
    # read in place when already C-contiguous float64 (the usual case), else converted once
    return np.ascontiguousarray(V, dtype=np.float64)


def _faces(F, number_of_vertices):
    F = np.asarray(F)
    if F.ndim != 2 or F.shape[1] != 4:
        raise InvalidMeshError(
            f"F must be an (m, 4) array of quad vertex indices, not an array of shape {F.shape}"
            + ("; qmp partitions pure quad meshes" if F.ndim == 2 and F.shape[1] == 3 else "")
        )
    if F.dtype.kind not in "iu":
        raise InvalidMeshError(f"F must hold integers (vertex indices), not dtype {F.dtype}")
    if F.size and F.dtype.kind == "i":
        negative = np.flatnonzero((F < 0).any(axis=1))
        if negative.size:
            f = int(negative[0])
            raise InvalidMeshError(f"face {f} refers to vertex {int(F[f].min())}: indices start at 0", "face", f)
    if F.dtype not in _INDEX_DTYPES:
        if F.size and F.max() > np.iinfo(np.int64).max:
            f = int(np.argmax(F.max(axis=1)))
            raise InvalidMeshError(
                f"face {f} refers to vertex {int(F[f].max())}, but there are only {number_of_vertices} vertices",
                "face",
                f,
            )
        F = F.astype(np.int64)
    # out-of-range indices, repeated corners and the rest: the library's checks, with its messages
    return np.ascontiguousarray(F)


def mesh_from_arrays(V, F):
    """The library's mesh of V, an (n, 3) array of coordinates, and F, an (m, 4) integer array of
    vertex indices (0-based), validated as a file is."""
    V = _vertices(V)
    return _qmp.mesh_from_arrays(V, _faces(F, len(V)))


def read_mesh(path):
    """The library's mesh of the OFF, OBJ or PLY file ``path``."""
    path = os.fspath(path)
    # the operating system's own errors for a file that is missing or not readable
    with open(path, "rb"):
        pass
    return _qmp.read(path)


def as_mesh(mesh, F=None):
    """The library's mesh of ``(V, F)``, a ``meshio.Mesh`` of quads, a path or a mesh made before."""
    if isinstance(mesh, _qmp.Mesh):
        if F is not None:
            raise TypeError("F is given with a mesh that has its faces already")
        return mesh
    if isinstance(mesh, (str, os.PathLike)):
        if F is not None:
            raise TypeError("F is given with a file: the file has its faces")
        return read_mesh(mesh)
    if F is None and hasattr(mesh, "points") and hasattr(mesh, "cells"):
        return _from_meshio(mesh)
    if F is None:
        raise TypeError("give V and F (arrays), a meshio.Mesh of quads or a file path")
    return mesh_from_arrays(mesh, F)


def _from_meshio(m):
    quads = [c.data for c in m.cells if c.type == "quad"]
    others = sorted({c.type for c in m.cells if c.type != "quad" and len(c.data)})
    if others:
        raise InvalidMeshError(
            "the meshio.Mesh has cells of type " + ", ".join(others) + "; qmp partitions pure quad meshes"
        )
    if not quads:
        raise InvalidMeshError("the mesh is empty: the meshio.Mesh has no quad cells")
    V = np.asarray(m.points)
    if V.ndim == 2 and V.shape[1] == 2:  # planar meshes: z = 0
        V = np.column_stack([V, np.zeros(len(V))])
    return mesh_from_arrays(V, quads[0] if len(quads) == 1 else np.concatenate(quads))
