"""qmp.MotorcycleGraph: the staged algorithm, stage by stage (``qmp::Motorcycle_graph``)."""

import math

from . import _qmp
from ._arrays import as_mesh
from .partition import DEFAULTS, Partition, _options

# the stages in the order the algorithm allows them
_SEEDING, _TRACED = "seeding", "traced"


class MotorcycleGraph:
    """The staged partitioning algorithm, for stage-by-stage work, as ``qmp::Motorcycle_graph``:

        g = qmp.MotorcycleGraph(V, F)        # validates the mesh
        g.add_extraordinary_seeds()          # one particle per edge of each extraordinary vertex
        g.add_feature_curves(rho=0.4)        # fc: feature curves as paths, particles at their free ends
        g.trace(speed_control=True)          # motorcycle tracing (False: constant speed, the MCG)
        g.cut_non_disk_regions()             # extra paths where a region is not a grid disk
        g.flip_paths()                       # path flipping
        g.remove_flat_paths()                # flat path removal
        p = g.partition()                    # a Partition, checked

    Seeds and feature curves come before ``trace``; cutting, flipping and removal after it;
    ``clear_paths`` starts again. A stage out of that order raises ``RuntimeError``. Each stage
    runs without the GIL, one at a time on one object. Keyword arguments are those of
    ``qmp.partition``, with its defaults (angles in radians).

    Args:
        V, F: the mesh, as for ``qmp.partition`` (arrays, a meshio.Mesh, or a path).
    """

    def __init__(self, V, F=None):
        self._graph = _qmp.MotorcycleGraph(as_mesh(V, F))
        self._state = _SEEDING
        self._method = "mcg"

    def _options(self, **parameters):
        p = dict(DEFAULTS)
        p.update(parameters)
        return _options("fc", p)

    def _require(self, state, stage):
        if self._state != state:
            when = "before trace()" if state == _SEEDING else "after trace()"
            raise RuntimeError(f"{stage}() runs {when}" + (" (clear_paths() starts again)" if state == _SEEDING else ""))

    def add_extraordinary_seeds(self):
        """Places one particle on each non-border edge of every extraordinary vertex.
        Returns the number of particles placed."""
        self._require(_SEEDING, "add_extraordinary_seeds")
        return self._graph.add_extraordinary_seeds()

    def add_feature_curves(self, *, rho=0.4, feature_length=0.1, tagging_distance=0.02, tau=None, tagging=True):
        """Extracts the feature curves and adds them as paths (method fc's seeds). Parameters as
        ``qmp.partition``'s: ``rho`` (radians, default 0.4), ``feature_length`` (fraction of the
        diagonal, default 0.1), ``tagging_distance`` (default 0.02), ``tau`` (edges, default
        None), ``tagging`` (default True). Returns the number of curves."""
        self._require(_SEEDING, "add_feature_curves")
        o = self._options(
            rho=rho, feature_length=feature_length, tagging_distance=tagging_distance, tau=tau, tagging=tagging
        )
        self._method = "fc"
        return self._graph.add_feature_curves(o)

    def trace(self, *, speed_control=True, min_speed=0.01):
        """Moves every placed particle until all have stopped: at the dihedral angle of their next
        edge (``speed_control=True``, default; ``min_speed`` > 0 bounds the speed, default 0.01)
        or at constant speed (False: the canonical motorcycle graph)."""
        self._require(_SEEDING, "trace")
        o = self._options(min_speed=min_speed)  # checks min_speed
        self._graph.trace(bool(speed_control), o.min_speed)
        if speed_control and self._method == "mcg":
            self._method = "sc"
        self._state = _TRACED

    def cut_non_disk_regions(self):
        """Cuts every region that is not an m x n grid disk with extra straight paths.
        Returns the number of paths added."""
        self._require(_TRACED, "cut_non_disk_regions")
        return self._graph.cut_non_disk_regions()

    def flip_paths(self, *, alpha=0.4, epsilon=1.0, flip_search="greedy", random_seed=0, number_of_iterations=None):
        """Path flipping on the current paths (parameters as ``qmp.partition``'s). Returns the
        iterations, candidates evaluated and G_W before and after."""
        self._require(_TRACED, "flip_paths")
        o = self._options(
            alpha=alpha,
            epsilon=epsilon,
            flip_search=flip_search,
            random_seed=random_seed,
            number_of_iterations=number_of_iterations,
        )
        if self._method in ("mcg", "sc"):
            self._method = "pf"
        return self._graph.flip_paths(o)

    def remove_flat_paths(self, *, alpha=0.4, epsilon=1.0, eta=0.0, smoothness=True, smooth_angle=math.radians(25)):
        """Flat path removal on the current paths (parameters as ``qmp.partition``'s). Returns
        what it removed and why it kept the others."""
        self._require(_TRACED, "remove_flat_paths")
        o = self._options(alpha=alpha, epsilon=epsilon, eta=eta, smoothness=smoothness, smooth_angle=smooth_angle)
        return self._graph.remove_flat_paths(o)

    def clear_paths(self):
        """Removes every path and seed, to start again."""
        self._graph.clear_paths()
        self._state = _SEEDING
        self._method = "mcg"

    @property
    def number_of_paths(self):
        return self._graph.number_of_paths

    def partition(self, *, alpha=0.4, epsilon=1.0, rho=0.4):
        """The partition of the current paths, checked as ``qmp.partition``'s (``PartitionError``
        if it is not structured, e.g. before ``cut_non_disk_regions``). ``alpha``, ``epsilon``:
        the path cost; ``rho``: the feature edges of the coverage."""
        self._require(_TRACED, "partition")
        o = self._options(alpha=alpha, epsilon=epsilon, rho=rho)
        return Partition(self._graph.result(o, self._method), dict(method=self._method, alpha=alpha, epsilon=epsilon, rho=rho))
