"""qmp.batch on a LocalCluster of two workers, against qmp_bench --format json."""

import pytest

import qmp
import qmp.batch
from conftest import run_json, tool

distributed = pytest.importorskip("distributed")

COMPARED = (
    "vertices",
    "faces",
    "extraordinary_vertices",
    "patches",
    "t_junctions",
    "plus_junctions",
    "paths",
    "cut_paths",
    "traced_edges",
    "feature_edges",
    "covered_feature_edges",
    "valid",
)


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


def test_rows_are_qmp_bench_s(client, shared_meshes, tmp_path):
    methods = ["mcg", "pf", "fc"]
    missing = tmp_path / "missing.off"
    rows = qmp.batch.run(list(shared_meshes) + [missing], methods=methods, client=client, frame=False)
    bench = run_json(tool("qmp_bench"), *shared_meshes, "--methods", ",".join(methods), "--format", "json", "--no-fit", "--quiet")
    assert len(rows) == len(shared_meshes) * len(methods) + 1
    assert rows[-1]["mesh"] == str(missing) and "missing.off" in rows[-1]["error"]
    for k, mesh in enumerate(bench["meshes"]):
        for i, method in enumerate(methods):
            row = rows[k * len(methods) + i]
            expected = dict(mesh, **mesh["methods"][method])
            assert (row["mesh"], row["method"]) == (mesh["file"], method)
            for key in COMPARED:
                assert row[key] == expected[key], (mesh["file"], method, key)
            assert row["cost"] == pytest.approx(expected["cost"], rel=1e-12)
            assert row["feature_coverage"] == pytest.approx(expected["feature_coverage"], rel=1e-12)
            if method != "mcg":
                assert row["flip_iterations"] == expected["flip_iterations"]
            if method == "fc":
                assert row["removed_paths"] == expected["removed_paths"]


def test_a_failing_mesh_keeps_the_others(client, tmp_path, bracket_file):
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    rows = qmp.batch.run([bad, bracket_file], methods=["mcg"], client=client, frame=False)
    assert "face 0 has 3 vertices" in rows[0]["error"]
    assert rows[1]["patches"] == qmp.partition(bracket_file, method="mcg").statistics.patches


def test_a_folder_and_a_frame(client, bracket_file):
    pandas = pytest.importorskip("pandas")
    frame = qmp.batch.run(bracket_file.parent, methods=["sc", "fc"], client=client)
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame["method"]) == ["sc", "fc"]


def test_runs_on_one_client_do_not_mix(client, bracket_file, tmp_path):
    # every task its own key: a second suite on the same cluster gets its own rows
    cube = tmp_path / "cube.off"
    from conftest import quad_cube, write_off

    write_off(cube, *quad_cube(3))
    first = qmp.batch.run([bracket_file], methods=["mcg"], client=client, frame=False)
    second = qmp.batch.run([cube], methods=["mcg"], client=client, frame=False)
    assert (first[0]["mesh"], second[0]["mesh"]) == (str(bracket_file), str(cube))
    assert second[0]["faces"] == 54
