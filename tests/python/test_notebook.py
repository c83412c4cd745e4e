"""examples/lecture.ipynb runs headless (nbclient, ipykernel) with the module
built here, and shows its plots and the image."""
import json
import os
import sys

import nbformat
from nbclient import NotebookClient


def test_the_lecture_notebook_runs_and_plots(source_dir, tmp_path):
    # A kernel that is this interpreter (Debian's python, which has numpy and
    # matplotlib), with the module on its path (PYTHONPATH, inherited).
    spec = tmp_path / "kernels" / "illum-test"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "illum test", "language": "python"}))
    os.environ["JUPYTER_PATH"] = str(tmp_path)
    os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"
    os.environ["PYDEVD_DISABLE_FILE_VALIDATION"] = "1"  # ipykernel's debugger: no warning
    nb = nbformat.read(source_dir / "examples" / "lecture.ipynb", as_version=4)
    NotebookClient(nb, kernel_name="illum-test", timeout=600,
                   resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    pngs = [o for o in outputs if "data" in o and "image/png" in o["data"]]
    # The two sweeps' figures, illum.Image's own PNG, the terms' figure.
    assert len(pngs) == 4, [o.get("data", {}).keys() for o in outputs]
    text = "".join(o.get("text", "") for o in outputs)
    assert "peak linear value" in text
    difference = float(text.split("sum of its terms:")[1].split()[0])
    assert difference < 1e-4
