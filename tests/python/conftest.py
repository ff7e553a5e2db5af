"""Shared fixtures: the two packaged FMUs (built by the test command before pytest runs)."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("CABLEROBOT_FMU_DIR", ROOT / "target" / "fmu"))


def _fmu(identifier):
    path = FMU_DIR / f"{identifier}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask fmu` first (the README's test command does)")
    return str(path)


@pytest.fixture(scope="session")
def plant_fmu():
    return _fmu("CableRobotPlant")


@pytest.fixture(scope="session")
def controller_fmu():
    return _fmu("CableRobotController")
