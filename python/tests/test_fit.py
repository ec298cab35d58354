"""qmp.fit, its figures against the tool's, and the STEP/IGES export."""

import inspect
import json
import subprocess

import numpy as np
import pytest

import qmp
from conftest import tool

pytestmark = pytest.mark.skipif(not qmp._qmp.has_fitting, reason="built without the fitting module")


@pytest.mark.parametrize("surface", ["watertight", "patches"])
def test_fit_is_the_tool_s(bracket_file, tmp_path, surface):
    p = qmp.partition(bracket_file)
    m = qmp.fit(p, surface=surface)
    assert m.number_of_surfaces == p.statistics.patches
    report = tmp_path / "fit.json"
    kind = "uniform" if surface == "patches" else "watertight"
    args = [str(tool("qmp")), "fit", str(bracket_file), "--report", str(report), "--surface", kind, "--quiet"]
    subprocess.run(args, check=True, capture_output=True)
    r = json.loads(report.read_text())
    assert r["partition"]["patches"] == p.statistics.patches
    for key in ("max", "rms", "max_relative", "rms_relative"):
        assert m.deviation[key] == pytest.approx(r["deviation"][key], rel=1e-9)
    c = r["continuity"]
    assert m.continuity["max_gap"] == pytest.approx(c["max_gap"], rel=1e-9, abs=1e-15)
    assert m.continuity["max_normal_jump_smooth"] == pytest.approx(c["smooth"]["max_normal_jump_degrees"], rel=1e-9)


def test_fit_checks_its_mesh(bracket_file):
    V, F = qmp.read(bracket_file)
    p = qmp.partition(V, F)
    assert qmp.fit(V, F, p).number_of_surfaces == p.statistics.patches
    with pytest.raises(ValueError, match="not the one the partition was made of"):
        qmp.fit(V + 1.0, F, p)
    with pytest.raises(ValueError, match="unknown surface"):
        qmp.fit(p, surface="nurbs")
    with pytest.raises(TypeError):
        qmp.fit(V, F)


def test_figures_are_finite_and_small(bracket_file):
    m = qmp.fit(qmp.partition(bracket_file))
    d, c = m.deviation, m.continuity
    assert 0 < d["rms"] <= d["max"] and d["max_relative"] < 0.05
    assert np.isfinite(list(v for v in c.values() if not isinstance(v, (list, dict)))).all()
    assert c["max_gap_relative"] < 1e-6  # watertight: the surfaces share their boundary curves
    assert "deviation" in repr(m)


@pytest.mark.skipif(not qmp._qmp.has_cad_export, reason="built without OpenCASCADE")
def test_step_and_iges(bracket_file, tmp_path):
    m = qmp.fit(qmp.partition(bracket_file))
    summary = m.to_step(tmp_path / "bracket.step")
    assert (tmp_path / "bracket.step").read_text().startswith("ISO-10303-21")
    assert summary["valid"] and summary["faces"] == m.number_of_surfaces and summary["free_edges"] == 0
    assert m.to_iges(tmp_path / "bracket.igs")["faces"] == m.number_of_surfaces
    assert (tmp_path / "bracket.igs").stat().st_size > 0
    assert qmp.fit(m.partition, surface="patches").to_step(tmp_path / "patches.step") is None
    with pytest.raises(FileNotFoundError):
        m.to_step(tmp_path / "no" / "such.step")


def test_fit_view(bracket_file):
    m = qmp.fit(qmp.partition(bracket_file))
    page = qmp.view(m)
    assert page.startswith("<!DOCTYPE html>") and '"fit"' in page
    assert m._repr_html_().startswith("<iframe")


def test_keyword_defaults_are_the_library_defaults():
    # The signature writes them for help(); qmp::bspline::defaults holds them for the library and the tool.
    signature = inspect.signature(qmp.fit).parameters
    for name, value in qmp._qmp.fit_defaults.items():
        assert signature[name].default == pytest.approx(value, rel=1e-15), name
