"""The course tutorial: docs/tutorial.ipynb runs top to bottom in a fresh kernel, headless, and is
what docs/tutorial.py says (the .py is the diffable source, the .ipynb is generated from it)."""
from __future__ import annotations

import json
import os
import shutil
import sys
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (pip install -e '.[test]')")
jupytext = pytest.importorskip("jupytext", reason="jupytext is not installed (pip install -e '.[test]')")
nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (pip install -e '.[test]')")
pytest.importorskip("ipykernel", reason="ipykernel is not installed (pip install -e '.[test]')")

REPO = Path(__file__).resolve().parents[2]
SOURCE, NOTEBOOK = REPO / "docs" / "tutorial.py", REPO / "docs" / "tutorial.ipynb"
KERNEL = "phri-tutorial"


def test_the_notebook_is_its_py_source_without_outputs():
    source = jupytext.read(SOURCE)
    committed = nbformat.read(NOTEBOOK, as_version=4)
    cells = lambda nb: [(c.cell_type, c.source) for c in nb.cells]  # noqa: E731
    assert cells(committed) == cells(source), "the notebook is stale: run `jupytext --sync docs/tutorial.py`"
    code = [c for c in committed.cells if c.cell_type == "code"]
    assert code and all(not c.outputs and c.execution_count is None for c in code), \
        "commit the notebook without outputs (jupytext --sync writes it so)"
    # and back: the notebook written as py:percent gives the same cells again
    assert cells(jupytext.reads(jupytext.writes(committed, "py:percent"), "py:percent")) == cells(source)


def kernel_manager(tmp: Path):
    """A kernel of this very interpreter: a kernel spec found elsewhere on the machine could name
    another Python, which would import another copy of the project."""
    from jupyter_client.kernelspec import KernelSpecManager
    from jupyter_client.manager import KernelManager

    spec = tmp / "kernels" / KERNEL
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": KERNEL, "language": "python"}))
    return KernelManager(kernel_name=KERNEL, kernel_spec_manager=KernelSpecManager(kernel_dirs=[str(spec.parent)]))


def execute(tmp: Path, paper_data: Path | None) -> str:
    """Run a copy of the notebook in ``tmp``; any cell error fails. Returns its printed text."""
    work = tmp / "run"
    work.mkdir()
    shutil.copy(NOTEBOOK, work / NOTEBOOK.name)
    nb = nbformat.read(work / NOTEBOOK.name, as_version=4)
    env = {k: v for k, v in os.environ.items() if k != "PHRI_WONG2023"}
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in [env.get("PYTHONPATH")] if p])
    env["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"
    if paper_data is not None:
        env["PHRI_WONG2023"] = str(paper_data)
    client = nbclient.NotebookClient(nb, km=kernel_manager(tmp), timeout=150,
                                     resources={"metadata": {"path": str(work)}})
    try:
        client.execute(env=env)
    finally:
        nbformat.write(nb, work / "executed.ipynb")  # what ran, for a look after a failure
    assert any(o.get("output_type") == "display_data" and "image/png" in o.get("data", {})
               for c in nb.cells for o in c.get("outputs", [])), "the tutorial drew no figure"
    return "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))


def test_the_tutorial_runs_on_the_synthetic_data(tmp_path):
    text = execute(tmp_path, None)
    assert "Using the committed synthetic data" in text
    assert "Case 2: safety stop off" in text


def test_the_tutorial_runs_on_the_papers_data(tmp_path, wong2023_dir):
    text = execute(tmp_path, wong2023_dir)
    assert "Using the paper's real data" in text and "paper: TP 607" in text
