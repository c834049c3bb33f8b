"""docs/notebooks/paper.ipynb executes from a clean kernel and draws its figures."""

import pathlib
import shutil

import nbclient
import nbformat

NOTEBOOK = pathlib.Path(__file__).resolve().parents[3] / "docs" / "notebooks" / "paper.ipynb"


def test_the_paper_notebook_executes(tmp_path):
    shutil.copy(NOTEBOOK, tmp_path / "paper.ipynb")
    nb = nbformat.read(tmp_path / "paper.ipynb", as_version=4)
    nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors
    for name in ["fig3_step_patterns.png", "speed_sweep.png", "fig4a_perturbation.png"]:
        assert (tmp_path / "figures" / name).stat().st_size > 10_000, name
    text = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))
    # The printed runs: the committed notebook's links and fingerprints are reproduced.
    committed = nbformat.read(NOTEBOOK, as_version=4)
    before = "".join(o.get("text", "") for c in committed.cells for o in c.get("outputs", []))
    assert text == before
