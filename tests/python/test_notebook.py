"""examples/rendezvous_quickstart.ipynb runs from top to bottom in a Jupyter kernel
(Debian: python3-nbclient, python3-ipykernel)."""
import os

import nbclient
import nbformat

from conftest import SOURCE_DIR


def test_quickstart_notebook_executes(monkeypatch):
    # The kernel inherits this environment (PYTHONPATH = this build tree), but
    # draws with Jupyter's inline backend, as it would for a user.
    monkeypatch.delenv("MPLBACKEND", raising=False)
    monkeypatch.setenv("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    examples = os.path.join(SOURCE_DIR, "examples")
    nb = nbformat.read(os.path.join(examples, "rendezvous_quickstart.ipynb"), as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": examples}}).execute()
    text = "\n".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                     for o in c.outputs if o.get("output_type") == "stream")
    assert "100 runs," in text
    assert "python:frozen on the reference engine" in text
    images = sum("image/png" in o.get("data", {}) for c in nb.cells if c.cell_type == "code"
                 for o in c.outputs)
    assert images >= 3  # Fig. 5 (rendezvous_plot), the same by hand, the histogram
