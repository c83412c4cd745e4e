"""`pip install .`: the Python package illum, its extension built by the
project's own CMake (the target illum_python), offline, with what Debian 12
has: python3-setuptools, python3-wheel, pybind11-dev (README, "Python").

    /usr/bin/python3 -m pip install --no-build-isolation --break-system-packages .

ILLUM_PIP_BUILD_DIR keeps the CMake build in a folder of your choice (to
rebuild incrementally); ILLUM_PIP_JOBS sets its parallelism (default 2).
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(illum VERSION ([0-9.]+)", text).group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    """Configures the repository with CMake for this interpreter and builds
    only the module (and libillum under it), then puts the module where
    setuptools expects the extension."""

    def build_extension(self, ext):
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve()
        build = pathlib.Path(os.environ.get("ILLUM_PIP_BUILD_DIR") or
                             pathlib.Path(self.build_temp).resolve() / "cmake")
        jobs = os.environ.get("ILLUM_PIP_JOBS", "2")
        subprocess.check_call([
            "cmake", "-S", str(ROOT), "-B", str(build), "-G", "Ninja",
            "-DCMAKE_BUILD_TYPE=Release", "-DILLUM_BUILD_TESTS=OFF", "-DILLUM_BUILD_PYTHON=ON",
            f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "illum_python",
                               "-j", jobs])
        built = sorted((build / "python" / "illum").glob("_illum*.so"))
        if len(built) != 1:
            raise RuntimeError(f"expected one built module in {build}/python/illum, got {built}")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    name="illum",
    version=project_version(),
    description="A CPU renderer of the classical illumination pipeline, from Python",
    packages=["illum"],
    package_dir={"": "python"},
    ext_modules=[CMakeExtension("illum._illum")],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
