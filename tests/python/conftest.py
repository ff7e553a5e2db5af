"""Shared fixtures: the packaged FMUs and systems (built by the test command before pytest runs)."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
# Where cargo builds: CARGO_TARGET_DIR when set (a relative one is the workspace's), never a stale ./target then.
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
FMU_DIR = pathlib.Path(os.environ.get("CABLEROBOT_FMU_DIR", TARGET / "fmu"))


def _built(name):
    path = FMU_DIR / name
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask fmu` first (the README's test command does)")
    return str(path)


def _fmu(identifier):
    return _built(f"{identifier}.fmu")


@pytest.fixture(scope="session")
def plant_fmu():
    return _fmu("CableRobotPlant")


@pytest.fixture(scope="session")
def controller_fmu():
    return _fmu("CableRobotController")


@pytest.fixture(scope="session")
def drives_fmu():
    return _fmu("CableRobotDrives")


@pytest.fixture(scope="session")
def cablesim():
    exe = TARGET / "release" / "cablesim"
    if not exe.exists():
        pytest.fail(f"{exe} is missing: run `cargo build --release --bin cablesim` (the test command does)")
    return str(exe)


@pytest.fixture(scope="session")
def cable_robot_ssp():
    return _built("CableRobot.ssp")


@pytest.fixture(scope="session")
def with_drives_ssp():
    return _built("CableRobotWithDrives.ssp")


def _fmu3(identifier):
    return _built(f"fmi3/{identifier}.fmu")


@pytest.fixture(scope="session")
def plant_fmu3():
    return _fmu3("CableRobotPlant")


@pytest.fixture(scope="session")
def controller_fmu3():
    return _fmu3("CableRobotController")


@pytest.fixture(scope="session")
def drives_fmu3():
    return _fmu3("CableRobotDrives")


# The shipped robots, whose FMUs `cargo xtask fmu` builds from robots/<name>.toml, with their stop times: every
# robot's FMUs get the cheap checks (they share binaries: the planar robot the paper's, the spatial ones two); the
# shared spatial binaries get the expensive ones once, through IPAnema 1, the paper's through the paper's FMUs.
ROBOTS = {"kntu_planar": 20.0, "ipanema1": 12.0, "cogiro": 15.0}


def robot_fmu(robot, part, fmi3=False):
    return _built(f"{robot}/{'fmi3/' if fmi3 else ''}{robot}_{part}.fmu")


@pytest.fixture(scope="session")
def robot_plant_fmu():
    return robot_fmu("ipanema1", "plant")


@pytest.fixture(scope="session")
def robot_controller_fmu():
    return robot_fmu("ipanema1", "controller")


@pytest.fixture(scope="session")
def robot_plant_fmu3():
    return robot_fmu("ipanema1", "plant", fmi3=True)


@pytest.fixture(scope="session")
def robot_controller_fmu3():
    return robot_fmu("ipanema1", "controller", fmi3=True)
