"""qmp.fit: B-spline surfaces on a partition, their deviation and continuity, STEP and IGES."""

import os

import numpy as np

from . import _qmp
from ._arrays import as_mesh
from ._html import notebook_frame
from .partition import Partition

SURFACES = ("watertight", "patches")


class Model:
    """B-spline surfaces fitted to the patches of a partition (``qmp::bspline``).

    Attributes:
        partition (Partition): the partition fitted.
        surface (str): "watertight" (neighbouring patches share their boundary curves, tangent
            continuous across smooth boundaries) or "patches" (the paper's: one uniform bicubic
            surface interpolating each patch's grid, each alone).
        deviation (dict): distance of the surfaces from the mesh: ``max``, ``rms`` (the mesh's
            units), ``max_relative``, ``rms_relative`` (of the bounding-box diagonal),
            ``bbox_diagonal``, ``samples_per_quad``, ``samples``, ``patches`` (per surface).
        continuity (dict): across the patch boundaries: ``max_gap`` (and ``max_gap_relative``),
            ``max_curve_gap``, normal jumps in degrees on smooth chains (``max_normal_jump_smooth``,
            ``mean_normal_jump_smooth``, ``..._interior``, ``..._at_vertices``) and on feature
            chains (``max_normal_jump_feature``, ``mean_normal_jump_feature``), chain counts.
        number_of_surfaces (int): one per patch.
        ms (float): the library's time of the fit and the measures, milliseconds.
    """

    def __init__(self, model, partition, surface):
        self._model = model
        self.partition = partition
        self.surface = surface
        self.deviation = model.deviation
        self.continuity = model.continuity
        self.number_of_surfaces = model.number_of_surfaces
        self.ms = model.ms

    def _export(self, write, path):
        if not _qmp.has_cad_export:
            raise RuntimeError("this qmp was built without OpenCASCADE: no STEP/IGES export")
        path = os.fspath(path)
        folder = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(folder):
            raise FileNotFoundError(f"cannot write {path}: the folder {folder} does not exist")
        return write(path)

    def to_step(self, path):
        """Writes the model to the STEP file ``path`` (AP214, millimetres, the mesh's coordinates).

        A watertight model is one B-rep whose faces share their edges (a solid per closed
        component); separate surfaces are a compound of faces.

        Returns:
            dict or None: for a watertight model, the B-rep's summary (``solids``, ``shells``,
            ``faces``, ``edges``, ``vertices``, ``valid``, ``free_edges``, ``border_chains``).
        Raises:
            OSError: the folder does not exist; RuntimeError: OpenCASCADE cannot write it.
        """
        return self._export(self._model.write_step, path)

    def to_iges(self, path):
        """Writes the model to the IGES file ``path`` (IGES 5.3 B-rep for a watertight model,
        trimmed surfaces otherwise). Returns and raises as ``to_step``."""
        return self._export(self._model.write_iges, path)

    def html(self):
        """The offline viewer's page of the fit: the sampled surfaces coloured by their deviation,
        switchable with the partitioned mesh, as ``qmp fit --html`` writes it."""
        return self._model.html()

    def _repr_html_(self):
        return notebook_frame(self.html())

    def __repr__(self):
        d = self.deviation
        return (
            f"<qmp.Model {self.surface}: {self.number_of_surfaces} surfaces, deviation max "
            f"{d['max_relative']:.3g} rms {d['rms_relative']:.3g} of the diagonal>"
        )


def fit(*mesh_and_partition, surface="watertight", feature_angle=0.4, samples_per_quad=8, samples_per_edge=8):
    """Fits B-spline surfaces to the patches of a partition and measures them, as ``qmp fit``.

    Call as ``fit(partition)``, or ``fit(V, F, partition)`` / ``fit(mesh, partition)`` with the
    mesh the partition was made of (checked to be the same).

    Args:
        surface (str): "watertight" (default): one bicubic surface per patch, neighbours sharing
            their boundary curves, tangent continuous across smooth boundaries, sharp along
            feature curves; "patches": the paper's, one uniform bicubic surface interpolating
            each patch's grid, each alone.
        feature_angle (float): radians; a boundary chain whose dihedral angle exceeds it on most
            of its edges is a feature curve, left sharp; default 0.4 (the tool's rho).
        samples_per_quad (int): >= 1, the deviation is measured at k x k samples per quad;
            default 8.
        samples_per_edge (int): >= 1, the continuity is measured at this many samples per
            boundary edge; default 8.

    Returns:
        Model: ``deviation``, ``continuity``, ``to_step(path)``, ``to_iges(path)``.

    Raises:
        PartitionError: a patch is not an m x n grid of quads.
        ValueError: a bad argument, or a mesh other than the partition's.
    """
    if not _qmp.has_fitting:
        raise RuntimeError("this qmp was built without the B-spline fitting module (Eigen)")
    if not mesh_and_partition or not isinstance(mesh_and_partition[-1], Partition):
        raise TypeError("fit needs a qmp.Partition (from qmp.partition) as its last positional argument")
    p = mesh_and_partition[-1]
    if len(mesh_and_partition) > 1:
        given = mesh_and_partition[:-1]
        if len(given) > 2:
            raise TypeError("fit takes (partition), (V, F, partition) or (mesh, partition)")
        mesh = as_mesh(*given)
        if mesh is not p.mesh and not (
            np.array_equal(mesh.faces(), p.mesh.faces()) and np.array_equal(mesh.vertices(), p.mesh.vertices())
        ):
            raise ValueError("the mesh given is not the one the partition was made of")
    if surface not in SURFACES:
        raise ValueError(f"unknown surface {surface!r} (available: watertight, patches)")
    for name, k in (("samples_per_quad", samples_per_quad), ("samples_per_edge", samples_per_edge)):
        if isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= 1000:
            raise ValueError(f"{name} must be an integer from 1 to 1000, not {k!r}")
    if not 0 <= feature_angle <= np.pi:
        raise ValueError(f"feature_angle must be from 0 to pi radians, not {feature_angle!r}")
    model = _qmp.fit(p._result, surface == "watertight", float(feature_angle), samples_per_quad, samples_per_edge)
    return Model(model, p, surface)
