"""The Python snippets of doc/python.md and README.md and the examples of examples/python run, in
order, as a reader would run them (in a folder holding bracket.off, the README's example)."""

import os
import re
import runpy
import shutil
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


def snippets(markdown):
    return re.findall(r"^```python\n(.*?)^```", markdown, re.M | re.S)


def test_doc_python_md_snippets_run(bracket_file, tmp_path, monkeypatch):
    blocks = snippets((SOURCE_DIR / "doc" / "python.md").read_text())
    assert len(blocks) >= 6
    shutil.copy(bracket_file, tmp_path / "bracket.off")
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "doc_python_md"}
    for i, code in enumerate(blocks):
        exec(compile(code, f"doc/python.md, python block {i + 1}", "exec"), namespace)
    assert (tmp_path / "fit.html").exists()


def test_readme_python_snippets_run(bracket_file, tmp_path, monkeypatch):
    blocks = snippets((SOURCE_DIR / "README.md").read_text())
    assert len(blocks) >= 1
    (tmp_path / "meshes").mkdir()
    shutil.copy(bracket_file, tmp_path / "bracket.off")
    shutil.copy(bracket_file, tmp_path / "meshes" / "bracket.off")
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "readme"}
    for i, code in enumerate(blocks):
        exec(compile(code, f"README.md, python block {i + 1}", "exec"), namespace)
    assert len(namespace["rows"]) == 2


@pytest.mark.parametrize(
    "example, arguments, outputs",
    [
        ("partition_and_plot.py", ["bracket.off", "patches.png"], ["patches.png"]),
        ("fit_and_export.py", ["bracket.off", "bracket.step"], ["bracket.step"]),
        ("batch_folder.py", ["meshes", "rows.csv"], ["rows.csv"]),
    ],
)
def test_examples_run(bracket_file, tmp_path, example, arguments, outputs):
    (tmp_path / "meshes").mkdir()
    shutil.copy(bracket_file, tmp_path / "bracket.off")
    shutil.copy(bracket_file, tmp_path / "meshes" / "bracket.off")
    env = dict(os.environ, MPLBACKEND="Agg")
    run = subprocess.run(
        [sys.executable, str(SOURCE_DIR / "examples" / "python" / example), *arguments],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    for name in outputs:
        assert (tmp_path / name).stat().st_size > 0, name
