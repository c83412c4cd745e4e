"""`pip install .` from the repository, offline, as the README says, into a
virtual environment that sees Debian's packages (numpy, setuptools, wheel);
the installed package then renders."""
import os
import subprocess
import sys

import pytest


def test_pip_install_from_the_repository_works_offline(source_dir, tmp_path):
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)  # not the build tree's module
    env["PIP_NO_INDEX"] = "1"  # offline: nothing may be downloaded
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    env["ILLUM_PIP_BUILD_DIR"] = str(tmp_path / "cmake")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)],
                   check=True)
    python = str(venv / "bin" / "python")
    # What the README says, less --break-system-packages (a venv needs none).
    subprocess.run([python, "-m", "pip", "install", "--no-build-isolation", str(source_dir)],
                   check=True, env=env, cwd=tmp_path)
    script = (
        "import illum, numpy as np, sys\n"
        "assert illum.__file__.startswith(sys.prefix), illum.__file__\n"
        "s = illum.Scene.from_dict({'image': {'width': 32, 'height': 24},"
        " 'objects': [{'primitive': 'sphere'}]})\n"
        "img = illum.Renderer().render(s)\n"
        "assert img.shape == (24, 32, 3) and img.max() > 0\n"
        "print('rendered', img.shape)\n")
    r = subprocess.run([python, "-c", script], env=env, cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout == "rendered (24, 32, 3)\n"
