"""qmp.partition: a quad mesh in, a structured partition out."""

import inspect
import math
import numbers
from dataclasses import dataclass
from typing import List, NamedTuple, Optional

import numpy as np

from . import _qmp
from ._arrays import as_mesh
from ._html import notebook_frame

METHODS = ("mcg", "sc", "pf", "fc")
# the parameters each applies to (an option that does nothing with the chosen method is an error)
_FC_ONLY = ("feature_length", "tagging_distance", "tau", "tagging", "eta", "smoothness", "smooth_angle")
_FLIPPING = ("flip_search", "random_seed", "number_of_iterations")


class Path(NamedTuple):
    """A path: a straight chain of mesh edges from its seed vertex to its end vertex."""

    vertices: np.ndarray  #: vertex indices, in order (int64)
    kind: str  #: "extraordinary", "cut", "feature_type1", "feature_type2", "feature_type3" or "feature_closed"
    end: str  #: why it ended: "boundary", "t_junction", "collision", "extraordinary" (or "running")
    cost: float  #: F(W) = -C(W) + alpha D(W)


@dataclass(frozen=True)
class Statistics:
    """The counts of a partition, as ``qmp_bench`` reports them per mesh and method."""

    patches: int
    t_junctions: int  #: regular interior vertices with exactly three path edges
    plus_junctions: int  #: regular interior vertices with four path edges
    paths: int
    cut_paths: int  #: paths added to cut regions that were not grid disks
    traced_edges: int
    extraordinary_vertices: int
    cost: float  #: G_W, the sum of F(W) over the paths
    feature_coverage: float  #: sum of theta over feature edges on paths / over all feature edges
    feature_edges: int  #: edges with theta > rho
    covered_feature_edges: int  #: feature edges on paths


class Stage(NamedTuple):
    """One stage of a run with ``stages=True``: mcg, sc, pf, fc (before flat path removal), removal."""

    name: str
    face_patch: np.ndarray
    paths: List[Path]
    statistics: Statistics
    ms: float  #: the library's time of the stage, milliseconds


def _paths(raw):
    return [Path(*p) for p in raw]


class Partition:
    """A structured partition of a quad mesh, checked by the library's checker (every patch an
    m x n grid disk, every path a straight chain of edges) before it is returned.

    Attributes:
        method (str): "mcg", "sc", "pf" or "fc".
        parameters (dict): every parameter of the run (angles in radians).
        face_patch (numpy.ndarray): (m,) int32, the patch of each face, patches numbered from 0 in
            the order of their first face.
        paths (list of Path): the patch boundaries inside the mesh.
        statistics (Statistics): patches, T-junctions, G_W (``cost``), feature coverage, ...
        stages (list of Stage): with ``stages=True``, each stage's partition; else empty.
        feature_curves (list of (numpy.ndarray, str)): fc's feature curves, vertices and type.
        extraordinary_vertices (numpy.ndarray): their indices.
        feature_edges (numpy.ndarray): (k, 2), the edges with theta > rho, by their vertices.
        flips (dict): iterations and candidates evaluated by path flipping (pf, fc).
        removal (dict or None): what flat path removal did (fc with ``remove_flat_paths``).
        timings_ms (dict): the library's time of each stage.
        ms (float): the library's time of the whole call (stages, check, costs), milliseconds.
        mesh: the library's mesh (``mesh.vertices()``, ``mesh.faces()``).
    """

    def __init__(self, result, parameters):
        data = result.data()
        self._result = result
        self._layout = None
        self.method = result.method
        self.parameters = parameters
        self.mesh = result.mesh
        self.face_patch = data["face_patch"]
        self.paths = _paths(data["paths"])
        self.statistics = Statistics(**data["statistics"])
        self.stages = [
            Stage(s["name"], s["face_patch"], _paths(s["paths"]), Statistics(**s["statistics"]), s["ms"])
            for s in data["stages"]
        ]
        self.feature_curves = data["feature_curves"]
        self.extraordinary_vertices = data["extraordinary_vertices"]
        self.feature_edges = data["feature_edges"]
        self.flips = data["flips"]
        self.removal = data.get("removal")
        self.timings_ms = data["timings_ms"]
        self.ms = data["ms"]

    @property
    def layout(self):
        """The coarse layout (computed on first use): ``patches`` (each with its grid size
        ``cols`` x ``rows``, ``corners``, ``sides`` as (chain, reversed, first) pieces, ``polygon``),
        ``chains`` (runs of boundary edges between junctions, with ``left_patch`` and
        ``right_patch``, -1 for the mesh border) and ``junctions`` (vertex indices)."""
        if self._layout is None:
            self._layout = self._result.layout()
        return self._layout

    def html(self):
        """The offline viewer's page of this partition (and of its stages), as a string."""
        return self._result.html()

    def _repr_html_(self):
        return notebook_frame(self.html())

    def __repr__(self):
        s = self.statistics
        return (
            f"<qmp.Partition {self.method}: {s.patches} patches, {s.t_junctions} T-junctions, "
            f"G_W {s.cost:.4g}, feature coverage {s.feature_coverage:.3f}>"
        )


def _number(name, value, low=-math.inf, high=math.inf, unit=""):
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, not {value!r}")
    if not low <= value <= high:
        bounds = f"from {low:g} to {high:g}" if high < math.inf else f"at least {low:g}"
        raise ValueError(f"{name} must be {bounds}{unit}, not {value!r}")
    return float(value)


def _integer(name, value, low, high):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not low <= value <= high:
        raise ValueError(f"{name} must be an integer from {low} to {high}, not {value!r}")
    return int(value)


def _options(method, p):
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r} (available: mcg, sc, pf, fc)")
    given = {k for k, v in p.items() if v != DEFAULTS[k]}
    if method != "fc":
        for k in _FC_ONLY:
            if k in given:
                raise ValueError(f"{k} applies to method 'fc' only, not {method!r}")
    if method in ("mcg", "sc"):
        for k in _FLIPPING:
            if k in given:
                raise ValueError(f"{k} applies to path flipping (methods 'pf' and 'fc'), not {method!r}")
    if method == "mcg" and "min_speed" in given:
        raise ValueError("min_speed applies to speed control (methods 'sc', 'pf' and 'fc'), not 'mcg'")
    if p["tau"] is not None:
        for k in ("feature_length", "tagging_distance"):
            if k in given:
                raise ValueError(f"{k} measures lengths relative to the model, tau counts edges: give one or the other")
    if "tagging_distance" in given and not p["tagging"]:
        raise ValueError("tagging_distance sets the tagging, which tagging=False turns off")
    if method == "fc" and not p["remove_flat_paths"]:
        for k in ("eta", "smoothness", "smooth_angle"):
            if k in given:
                raise ValueError(f"{k} applies to flat path removal, which remove_flat_paths=False turns off")
    if "smooth_angle" in given and not p["smoothness"]:
        raise ValueError("smooth_angle sets the smoothness criterion, which smoothness=False turns off")
    if p["flip_search"] not in ("greedy", "random"):
        raise ValueError(f"unknown flip_search {p['flip_search']!r} (available: greedy, random)")

    o = _qmp.Options()
    o.method = method
    o.alpha = _number("alpha", p["alpha"])
    o.epsilon = _number("epsilon", p["epsilon"], 0, math.pi, " radians")
    o.rho = _number("rho", p["rho"], 0, math.pi, " radians")
    o.min_speed = _number("min_speed", p["min_speed"], 1e-300)
    o.random_flip_search = p["flip_search"] == "random"
    o.random_seed = _integer("random_seed", p["random_seed"], 0, 2**31 - 1)
    if p["number_of_iterations"] is not None:
        o.number_of_iterations = _integer("number_of_iterations", p["number_of_iterations"], 0, 2**63 - 1)
    o.feature_length = _number("feature_length", p["feature_length"], 0, 1, " (a fraction of the diagonal)")
    o.tagging_distance = _number("tagging_distance", p["tagging_distance"], 0, 1, " (a fraction of the diagonal)")
    o.tau = None if p["tau"] is None else _integer("tau", p["tau"], 1, 1000000)
    o.tagging = bool(p["tagging"])
    o.remove_flat_paths = bool(p["remove_flat_paths"])
    o.eta = _number("eta", p["eta"])
    o.smoothness = bool(p["smoothness"])
    o.smooth_angle = _number("smooth_angle", p["smooth_angle"], 0, math.pi, " radians")
    return o


def partition(
    V,
    F=None,
    *,
    method="fc",
    alpha=0.4,
    epsilon=1.0,
    rho=0.4,
    min_speed=0.01,
    flip_search="greedy",
    random_seed=0,
    number_of_iterations=None,
    feature_length=0.1,
    tagging_distance=0.02,
    tau=None,
    tagging=True,
    remove_flat_paths=True,
    eta=0.0,
    smoothness=True,
    smooth_angle=math.radians(25),
    stages=False,
):
    """Partitions a pure quad mesh into structured patches (m x n grids of quads, no extraordinary
    vertex inside, T-junctions allowed), as ``qmp::partition_quad_mesh`` and ``qmp partition`` do.

    The mesh is ``V, F`` (V an (n, 3) float64 array of coordinates, F an (m, 4) integer array of
    0-based vertex indices, counter-clockwise seen from outside; read in place when C-contiguous
    float64 and int32/int64), a ``meshio.Mesh`` of quads, or the path of an OFF, OBJ or PLY file.
    The library validates it and names the first offending element in an ``InvalidMeshError``.
    The GIL is released while the library computes. Angles are in radians.

    Args:
        method (str): "fc" (default): the paper's feature-aware method: feature curves as extra
            seeds, speed control, path flipping, then flat path removal; "mcg": the motorcycle
            graph of Eppstein et al.; "sc": speed control (particles run at the dihedral angle of
            their edge); "pf": speed control, then path flipping.
        alpha (float): weight of flat edges in the path cost F(W) = -C(W) + alpha D(W); default 0.4.
        epsilon (float): radians in [0, pi]; an edge with dihedral angle <= epsilon is flat in the
            path cost; default 1.0 (0.2 suits smooth models).
        rho (float): radians in [0, pi]; feature edges have a dihedral angle > rho: they make fc's
            feature curves and the reported feature coverage; default 0.4.
        min_speed (float): > 0, the lower bound of the speed-control speed (sc, pf, fc); default 0.01.
        flip_search (str): path flipping's search (pf, fc): "greedy" (default) or "random".
        random_seed (int): seed of the random search, 0 to 2**31 - 1; default 0.
        number_of_iterations (int or None): the most flips applied (pf, fc); default None, unbounded.
        feature_length (float): fc: feature curves shorter than this fraction of the bounding-box
            diagonal are discarded, in [0, 1]; default 0.1.
        tagging_distance (float): fc: tagging looks this fraction of the diagonal beside a feature
            curve, in [0, 1]; default 0.02.
        tau (int or None): fc: the paper's reading instead, in edges: feature curves of fewer than
            tau edges are discarded and tagging looks one quad beside a curve; excludes
            feature_length and tagging_distance; default None (lengths are measured).
        tagging (bool): fc: drop the sharp edges alongside a kept feature curve; default True.
        remove_flat_paths (bool): fc: flat path removal after the method; default True (as the tool).
        eta (float): removal removes paths with F(W) > eta; default 0.
        smoothness (bool): removal's boundary smoothness criterion; default True.
        smooth_angle (float): radians in [0, pi], the angle P of the smoothness criterion: a path
            is kept where removing it would leave a kink above P; default 25 degrees (0.4363).
        stages (bool): also run the methods before this one (mcg, sc, pf) and keep each stage's
            partition in ``Partition.stages`` (for fc with removal, also fc before removal);
            default False.

    An option that does nothing with the chosen method (tau with "mcg", smooth_angle with
    smoothness=False, ...) is an error, as on the tool's command line.

    Returns:
        Partition: face_patch, paths, statistics, layout, stages (each partition checked).

    Raises:
        InvalidMeshError (a ValueError): the mesh is not a valid quad mesh, or V or F has the wrong
            shape or dtype; MeshFileError (also an OSError) for a file that cannot be parsed;
            FileNotFoundError, PermissionError for a file that cannot be opened.
        ValueError: a parameter out of its range.
        PartitionError: no valid partition could be made.
        MemoryError: the mesh does not fit in memory.
    """
    arguments = locals()
    parameters = {name: arguments[name] for name in DEFAULTS}
    options = _options(method, parameters)
    mesh = as_mesh(V, F)
    result = _qmp.partition(mesh, method, options, bool(stages))
    return Partition(result, dict(method=method, **parameters))


# The keyword defaults of partition() (the library's, qmp::defaults), written once: in its signature.
DEFAULTS = {
    name: parameter.default
    for name, parameter in inspect.signature(partition).parameters.items()
    if parameter.kind is inspect.Parameter.KEYWORD_ONLY and name not in ("method", "stages")
}

def read(path):
    """Reads an OFF, OBJ or PLY file (by its extension) of a pure quad mesh, as the tool does.

    Args:
        path (str or os.PathLike): the file.

    Returns:
        (V, F): V an (n, 3) float64 array of coordinates, F an (m, 4) int64 array of 0-based
        vertex indices, in the file's order.

    Raises:
        FileNotFoundError, PermissionError: the file cannot be opened.
        MeshFileError (an OSError and an InvalidMeshError): the file cannot be parsed; the message
            gives the file, the line and what was expected.
        InvalidMeshError (a ValueError): the file is read but is no valid quad mesh (the message
            names the first offending face, vertex or edge).
        MemoryError: the mesh does not fit in memory.
    """
    from ._arrays import read_mesh

    mesh = read_mesh(path)
    return mesh.vertices(), mesh.faces()
