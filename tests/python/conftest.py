# Shared fixtures of the Python module's tests. ctest sets PYTHONPATH (the module), WMR_CLI (the
# wmr binary) and WMR_SOURCE_DIR; run by hand, they default to the repository's build/.
import os
import pathlib
import sys

import pytest

SOURCE = pathlib.Path(os.environ.get("WMR_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = pathlib.Path(os.environ.get("WMR_CLI", SOURCE / "build" / "wmr"))
if "PYTHONPATH" not in os.environ:
    sys.path.insert(0, str(SOURCE / "build" / "python"))

import wmr  # noqa: E402


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def cli():
    return CLI


@pytest.fixture
def line():
    return wmr.load_scenario(SOURCE / "configs" / "paper" / "line.yaml")


@pytest.fixture
def sine():
    return wmr.load_scenario(SOURCE / "configs" / "paper" / "sine.yaml")
