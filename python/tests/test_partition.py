"""qmp.read and qmp.partition against the tool, on arrays, files and meshio meshes."""

import inspect
import json
import math
import re
import subprocess
import threading

import numpy as np
import pytest

import qmp
from conftest import SHARED_MESHES, quad_cube, tool, write_off


def tool_report(path, tmp_path, *options):
    report = tmp_path / "report.json"
    subprocess.run(
        [str(tool("qmp")), "partition", str(path), "--report", str(report), "-o", str(tmp_path / "out.ply"), *options],
        check=True,
        capture_output=True,
    )
    return json.loads(report.read_text())


def test_cube_has_six_patches():
    V, F = quad_cube(4)
    p = qmp.partition(V, F)
    assert p.statistics.patches == 6
    assert p.statistics.t_junctions == 0
    assert p.face_patch.shape == (len(F),) and p.face_patch.dtype == np.int32
    assert sorted(np.unique(p.face_patch)) == list(range(6))
    assert p.statistics.feature_coverage == pytest.approx(1.0)
    assert all(path.vertices.dtype == np.int64 and len(path.vertices) >= 2 for path in p.paths)
    assert len(p.layout["patches"]) == 6


@pytest.mark.parametrize("method", qmp.METHODS)
def test_partition_is_the_tool_s(bracket_file, tmp_path, method):
    r = tool_report(bracket_file, tmp_path, "--method", method)
    p = qmp.partition(bracket_file, method=method)
    assert p.statistics.patches == r["patches"]
    assert p.statistics.t_junctions == r["t_junctions"]
    assert p.statistics.cost == pytest.approx(r["cost"], rel=1e-12)
    assert p.statistics.feature_coverage == pytest.approx(r["feature_coverage"]["weight"], rel=1e-12)
    assert p.face_patch.tolist() == r["face_patch"]
    assert [pth.vertices.tolist() for pth in p.paths] == [pth["vertices"] for pth in r["paths"]]
    assert [(pth.kind, pth.end) for pth in p.paths] == [(pth["kind"], pth["end"]) for pth in r["paths"]]
    assert len(p.layout["patches"]) == r["patches"]


def test_parameters_are_the_tool_s(bracket_file, tmp_path):
    r = tool_report(bracket_file, tmp_path, "--tau", "8", "--smooth-angle", "40deg", "--alpha", "0.6")
    p = qmp.partition(bracket_file, tau=8, smooth_angle=math.radians(40), alpha=0.6)
    assert (p.statistics.patches, p.statistics.t_junctions) == (r["patches"], r["t_junctions"])
    assert p.face_patch.tolist() == r["face_patch"]


def test_arrays_meshio_and_file_agree(bracket_file):
    import meshio

    V, F = qmp.read(bracket_file)
    assert V.shape[1] == 3 and V.dtype == np.float64 and F.shape[1] == 4 and F.dtype == np.int64
    from_file = qmp.partition(bracket_file)
    for p in (
        qmp.partition(V, F),
        qmp.partition(V, F.astype(np.int32)),
        qmp.partition(np.asfortranarray(V), F.astype(np.uint32)),
        qmp.partition(meshio.Mesh(V, [("quad", F)])),
        qmp.partition(str(bracket_file)),
    ):
        assert p.face_patch.tolist() == from_file.face_patch.tolist()
        assert p.statistics == from_file.statistics


def test_stages_give_each_stage_s_partition(bracket_file):
    p = qmp.partition(bracket_file, stages=True)
    assert [s.name for s in p.stages] == ["mcg", "sc", "pf", "fc", "removal"]
    for s, method in zip(p.stages[:3], ("mcg", "sc", "pf")):
        alone = qmp.partition(bracket_file, method=method)
        assert s.face_patch.tolist() == alone.face_patch.tolist()
        assert s.statistics.patches == alone.statistics.patches
    assert p.stages[-1].face_patch.tolist() == p.face_patch.tolist()
    assert p.stages[-1].statistics == p.statistics
    fc = p.stages[3]
    assert fc.statistics.patches == len(np.unique(fc.face_patch)) >= p.statistics.patches
    assert qmp.partition(bracket_file).stages == []


def test_two_threads_give_the_sequential_results(bracket_file):
    V1, F1 = qmp.read(bracket_file)
    V2, F2 = quad_cube(12)
    sequential = [qmp.partition(V1, F1), qmp.partition(V2, F2)]
    results = [None, None]

    def run(i, V, F):
        results[i] = qmp.partition(V, F)

    threads = [threading.Thread(target=run, args=(0, V1, F1)), threading.Thread(target=run, args=(1, V2, F2))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(results, sequential):
        assert a.face_patch.tolist() == b.face_patch.tolist()
        assert a.statistics == b.statistics
        assert [p.vertices.tolist() for p in a.paths] == [p.vertices.tolist() for p in b.paths]


def test_the_gil_is_released_while_partitioning(bracket_file):
    # a Python thread keeps running while another partitions
    V, F = quad_cube(40)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)

    t = threading.Thread(target=count)
    t.start()
    try:
        # On a loaded machine the counting thread may get no core during one call: up to 20 calls.
        # Were the GIL held, no call would see more than the few ticks of a switch interval.
        most = 0
        for _ in range(20):
            before = len(ticks)
            qmp.partition(V, F, method="fc")
            most = max(most, len(ticks) - before)
            if most > 100:
                break
    finally:
        done.set()
        t.join()
    assert most > 100


@pytest.mark.parametrize(
    "V, F, message",
    [
        (np.zeros((4, 2)), [[0, 1, 2, 3]], r"V must be an \(n, 3\) array"),
        (np.zeros((4, 3)), [[0, 1, 2]], r"F must be an \(m, 4\) array.*pure quad"),
        (np.zeros((4, 3)), [[0.0, 1.0, 2.0, 3.0]], "F must hold integers"),
        (np.array([["a", "b", "c"]] * 4), [[0, 1, 2, 3]], "V must hold numbers"),
        (np.zeros((4, 3)), [[0, 1, 2, -1]], "face 0 refers to vertex -1"),
        (np.eye(4, 3), [[0, 1, 2, 9]], r"face 0 refers to vertex 9, but there are only 4 vertices"),
        (np.eye(4, 3), [[0, 1, 1, 2]], "face 0 uses vertex 1 twice"),
        (np.zeros((0, 3)), np.zeros((0, 4), dtype=int), "empty"),
        ([[0, 0, 0], [1, 0, 0], [1, 1, math.nan], [0, 1, 0]], [[0, 1, 2, 3]], "vertex 2 has a coordinate"),
    ],
)
def test_bad_arrays_give_clear_errors(V, F, message):
    with pytest.raises(qmp.InvalidMeshError, match=message) as e:
        qmp.partition(V, F)
    assert isinstance(e.value, ValueError)


def test_errors_name_the_element():
    V, F = quad_cube(3)
    F = F.copy()
    F[5] = F[5][::-1]  # one face flipped
    with pytest.raises(qmp.InvalidMeshError) as e:
        qmp.partition(V, F)
    assert e.value.element in ("edge", "face") and "orient" in str(e.value)
    V[7, 1] = math.inf
    with pytest.raises(qmp.InvalidMeshError, match="vertex 7") as e:
        qmp.partition(V, quad_cube(3)[1])
    assert (e.value.element, e.value.index) == ("vertex", 7)


def test_file_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        qmp.read(tmp_path / "missing.off")
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1\n4 0 1 2 3\n")
    with pytest.raises(qmp.MeshFileError, match="bad.off") as e:
        qmp.read(bad)
    assert isinstance(e.value, OSError) and isinstance(e.value, ValueError) and e.value.element == "file"
    with pytest.raises(OSError):
        qmp.partition(bad)


def test_shared_bad_meshes_raise_and_never_crash():
    folder = SHARED_MESHES / "bad"
    if not folder.is_dir():
        pytest.skip(f"{folder} is not present")
    # botijo_header_N_OFF.off may be read as NOFF or refused (../shared/meshes/README.md)
    paths = [p for p in sorted(folder.iterdir()) if p.name != "botijo_header_N_OFF.off"]
    assert len(paths) >= 10
    for path in paths:
        with pytest.raises(qmp.InvalidMeshError) as e:
            qmp.read(path)
        assert str(e.value)


@pytest.mark.parametrize(
    "options, message",
    [
        (dict(method="xyz"), "unknown method"),
        (dict(epsilon=4.0), "epsilon must be from 0 to 3.14159"),
        (dict(rho=math.nan), "rho must be a finite number"),
        (dict(smooth_angle=25.0), "smooth_angle must be from 0 to 3.14159"),
        (dict(method="mcg", tau=8), "tau applies to method 'fc' only"),
        (dict(method="sc", flip_search="random"), "flip_search applies to path flipping"),
        (dict(tau=8, feature_length=0.2), "give one or the other"),
        (dict(remove_flat_paths=False, eta=1.0), "remove_flat_paths=False turns off"),
        (dict(flip_search="best"), "unknown flip_search"),
        (dict(random_seed=-1), "random_seed must be an integer"),
    ],
)
def test_bad_parameters(options, message):
    V, F = quad_cube(2)
    with pytest.raises(ValueError, match=message):
        qmp.partition(V, F, **options)


def test_help_lists_every_parameter_with_its_default():
    doc = inspect.getdoc(qmp.partition)
    entries = dict(re.findall(r"^    (\w+) \((.*?)(?=^    \S|^\S|\Z)", doc, re.M | re.S))
    for name in inspect.signature(qmp.partition).parameters:
        if name in ("V", "F"):
            continue
        assert name in entries, f"{name} is not documented"
        assert "default" in entries[name].lower(), f"{name}: no default in its entry"
    for angle in ("epsilon", "rho", "smooth_angle"):
        assert "radians" in entries[angle]


def test_partition_view_and_notebook(bracket_file, tmp_path):
    p = qmp.partition(bracket_file, stages=True)
    page = qmp.view(p)
    assert page.startswith("<!DOCTYPE html>") and "three" in page.lower()
    path = qmp.view(p, tmp_path / "view.html")
    assert (tmp_path / "view.html").read_text() == page and str(path).endswith("view.html")
    frame = p._repr_html_()
    assert frame.startswith("<iframe srcdoc=") and "&lt;" in frame
    assert "patches" in repr(p)


def test_stage_by_stage_is_partition_s(bracket_file):
    g = qmp.MotorcycleGraph(bracket_file)
    with pytest.raises(RuntimeError, match="after trace"):
        g.flip_paths()
    assert g.add_extraordinary_seeds() > 0
    assert g.add_feature_curves() > 0
    g.trace()
    with pytest.raises(RuntimeError, match="before trace"):
        g.add_extraordinary_seeds()
    g.cut_non_disk_regions()
    g.flip_paths()
    removal = g.remove_flat_paths()
    p = g.partition()
    alone = qmp.partition(bracket_file, method="fc")
    assert p.face_patch.tolist() == alone.face_patch.tolist()
    assert p.statistics == alone.statistics
    assert removal["removed"] == alone.removal["removed"]
    g.clear_paths()
    g.add_extraordinary_seeds()
    g.trace(speed_control=False)
    g.cut_non_disk_regions()
    assert g.partition().face_patch.tolist() == qmp.partition(bracket_file, method="mcg").face_patch.tolist()


def test_keyword_defaults_are_the_library_defaults():
    # The signature writes them for help(); qmp::defaults holds them for the library and the tool.
    signature = inspect.signature(qmp.partition).parameters
    for name, value in qmp._qmp.partition_defaults.items():
        assert signature[name].default == pytest.approx(value, rel=1e-15), name
