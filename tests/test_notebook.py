"""The example notebook runs, cell by cell, in a Jupyter kernel, and shows what it says: the derivation
of sheet 03, problem 1 as HTML with MathML and the sheet's torques τ = (18.7071, 12.7071, 16.4853, 8)."""
from __future__ import annotations

import pytest

from tests.conftest import ROOT

NOTEBOOK = ROOT / "examples" / "notebooks" / "sheet03-problem1.ipynb"
SHEET_TAU = ("18.7071", "12.7071", "16.4853")        # the sheet's solution; 8 is a plain "8"


def _executed():
    nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (the test extra)")
    nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (the test extra)")
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(NOTEBOOK.parent)}})
    kernel = client.setup_kernel()
    try:
        kernel.__enter__()
    except Exception as exc:       # noqa: BLE001 - no kernel here: say why
        pytest.skip(f"a Jupyter kernel (python3, ipykernel) cannot start here: {exc!r}")
    try:
        for index, cell in enumerate(notebook.cells):
            client.execute_cell(cell, index)
    finally:
        kernel.__exit__(None, None, None)
    return notebook


@pytest.mark.slow
def test_the_notebook_runs_and_shows_the_derivation_with_mathml_and_the_sheets_torques():
    notebook = _executed()
    html = [output["data"]["text/html"] for cell in notebook.cells if cell.cell_type == "code"
            for output in cell.get("outputs", ()) if "text/html" in output.get("data", {})]
    derivation = next(h for h in html if "<details>" in h)       # the cell that shows d
    assert "<math" in derivation and all(number in derivation for number in SHEET_TAU)
    assert "<svg" in derivation                                   # the picture, inline
    assert any("<table>" in h for h in html)                      # the robot's DH table
    errors = [o for cell in notebook.cells for o in cell.get("outputs", ()) if o.get("output_type") == "error"]
    assert not errors
    last = notebook.cells[-1].outputs[0]["data"]["text/plain"]
    assert all(n in last for n in SHEET_TAU)
