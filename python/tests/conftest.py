"""Shared fixtures of the phm Python tests (run by ctest: PYTHONPATH=<build>/python)."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

DATA = pathlib.Path(os.environ.get("PHM_TEST_DATA_DIR", pathlib.Path(__file__).resolve().parents[2] / "tests" / "data"))


@pytest.fixture
def data_dir():
    return DATA


@pytest.fixture
def gmm_data():
    return np.loadtxt(DATA / "gmm" / "data.csv", delimiter=",", skiprows=1)


@pytest.fixture
def cli():
    """Run the phm command line tool (skip when the build has no tools)."""
    path = os.environ.get("PHM_CLI", "")
    if not path or not os.path.exists(path):
        pytest.skip("the phm command line tool is not built (PHM_CLI)")

    def run(*args):
        return subprocess.run([path, *map(str, args)], check=True, capture_output=True, text=True)

    return run
