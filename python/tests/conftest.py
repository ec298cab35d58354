"""Meshes and paths shared by the tests of the Python package."""

import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("QMP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("QMP_BUILD_DIR", SOURCE_DIR / "build"))
SHARED_MESHES = SOURCE_DIR.parent / "shared" / "meshes"


def quad_cube(n=4, size=1.0):
    """The surface of a cube, each side an n x n grid of quads, oriented outwards (8 extraordinary
    vertices of valence 3, 12 sharp edges)."""
    index, V, F = {}, [], []

    def vertex(p):
        if p not in index:
            index[p] = len(V)
            V.append(p)
        return index[p]

    # origin, u, v with u x v the outward normal
    frames = [
        ((0, 0, n), (1, 0, 0), (0, 1, 0)),
        ((0, 0, 0), (0, 1, 0), (1, 0, 0)),
        ((n, 0, 0), (0, 1, 0), (0, 0, 1)),
        ((0, 0, 0), (0, 0, 1), (0, 1, 0)),
        ((0, n, 0), (0, 0, 1), (1, 0, 0)),
        ((0, 0, 0), (1, 0, 0), (0, 0, 1)),
    ]
    for o, du, dv in frames:
        for i in range(n):
            for j in range(n):
                F.append(
                    [
                        vertex(tuple(o[k] + (i + a) * du[k] + (j + b) * dv[k] for k in range(3)))
                        for a, b in ((0, 0), (1, 0), (1, 1), (0, 1))
                    ]
                )
    return np.array(V, dtype=np.float64) * (size / n), np.array(F, dtype=np.int64)


def write_off(path, V, F):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(V)} {len(F)} 0\n")
        for p in V:
            out.write(" ".join(repr(float(x)) for x in p) + "\n")
        for q in F:
            out.write("4 " + " ".join(str(int(i)) for i in q) + "\n")


def tool(name):
    """build/bin/NAME (the tool or the benchmark), or skip where the C++ was not built."""
    path = BUILD_DIR / "bin" / name
    if not path.exists():
        pytest.skip(f"{path} is not built (set QMP_BUILD_DIR to the C++ build)")
    return path


@pytest.fixture(scope="session")
def bracket_file(tmp_path_factory):
    """The tool's built-in example (an L-shaped bracket with a hole, 1312 quads) as an OFF file."""
    path = tmp_path_factory.mktemp("bracket") / "bracket.off"
    subprocess.run([str(tool("qmp")), "example", "bracket", "-o", str(path)], check=True, capture_output=True)
    return path


@pytest.fixture(scope="session")
def shared_meshes():
    """A few of ../shared/meshes (skipped where the folder is absent)."""
    names = ["cad/bolt.obj", "paper/fandisk.off", "boundary/enneper.obj"]
    paths = [SHARED_MESHES / n for n in names]
    if not all(p.exists() for p in paths):
        pytest.skip(f"{SHARED_MESHES} is not present")
    return paths


def run_json(*args):
    import json

    out = subprocess.run([str(a) for a in args], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


@pytest.fixture
def workdir(tmp_path):
    yield tmp_path
    shutil.rmtree(tmp_path, ignore_errors=True)
