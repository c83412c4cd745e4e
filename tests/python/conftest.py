"""The Python tests' set-up: the module built by CMake (PYTHONPATH, set by
ctest), the command line beside it, and a folder for what they write."""
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("ILLUM_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture(scope="session")
def illum_binary():
    path = os.environ.get("ILLUM_BINARY")
    if not path:
        pytest.fail("ILLUM_BINARY is not set: run these tests through ctest")
    return path


@pytest.fixture
def out_dir(tmp_path):
    return tmp_path


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR
