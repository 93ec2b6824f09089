"""Shared fixtures: the FMUs are built once per test session into a temporary folder."""
import pytest

from ringfmu.fmi.build import build


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory):
    dest = tmp_path_factory.mktemp("fmus")
    build(dest)
    return dest
