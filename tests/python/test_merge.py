"""`cargo xtask fmu --merge DIR...`: other platforms' builds (here a second platform's folder made by the test from
ours) merged into one archive per FMU that still loads in fmpy; a description that differs, or a binary that
clashes, refused; and the release workflow that makes those builds valid against GitHub's workflow schema."""

import os
import pathlib
import subprocess
import sys
import zipfile

import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, ROOT

PLATFORMS = {"binaries/linux64/": ("binaries/win64/", ".dll"), "binaries/x86_64-linux/": ("binaries/x86_64-windows/", ".dll")}


def other_platform(out, change=None):
    """A copy of our target/fmu folder as a Windows build would make it: each binary renamed for that platform
    (its bytes a stand-in), everything else the same; `change(name, entries)` may alter an archive."""
    for sub in ("", "fmi3"):
        (out / sub).mkdir(parents=True, exist_ok=True)
        for fmu in sorted((FMU_DIR / sub).glob("*.fmu")):
            with zipfile.ZipFile(fmu) as z:
                entries = {n: z.read(n) for n in z.namelist()}
            moved = {}
            for name, data in entries.items():
                for ours, (theirs, suffix) in PLATFORMS.items():
                    if name.startswith(ours):
                        name = theirs + pathlib.Path(name).stem + suffix
                        data = b"MZ stand-in for " + data[:64]
                moved[name] = data
            if change:
                change(fmu.name, moved)
            with zipfile.ZipFile(out / sub / fmu.name, "w", zipfile.ZIP_DEFLATED) as z:
                for name, data in moved.items():
                    z.writestr(name, data)
    return out


def merge(*dirs):
    cargo = os.environ.get("CARGO", "cargo")
    return subprocess.run([cargo, "xtask", "fmu", "--merge", *map(str, dirs)], cwd=ROOT, capture_output=True, text=True)


def test_a_second_platforms_build_merges_into_archives_that_still_load_in_fmpy(tmp_path):
    result = merge(other_platform(tmp_path / "windows"))
    assert result.returncode == 0, result.stderr
    merged = FMU_DIR / "merged"
    with zipfile.ZipFile(merged / "CableRobotPlant.fmu") as z:
        names = set(z.namelist())
    assert {"binaries/linux64/CableRobotPlant.so", "binaries/win64/CableRobotPlant.dll"} <= names
    with zipfile.ZipFile(merged / "fmi3" / "CableRobotPlant.fmu") as z:
        names = set(z.namelist())
    assert {"binaries/x86_64-linux/CableRobotPlant.so", "binaries/x86_64-windows/CableRobotPlant.dll"} <= names
    for fmu in [merged / "CableRobotPlant.fmu", merged / "fmi3" / "CableRobotPlant.fmu"]:
        assert validate_fmu(str(fmu)) == []
        r = simulate_fmu(str(fmu), stop_time=0.1, output=["y"])
        assert len(r) > 10


def test_a_build_of_another_model_version_or_a_clashing_binary_is_refused(tmp_path):
    def other_description(name, entries):
        if name == "CableRobotController.fmu":
            entries["modelDescription.xml"] = entries["modelDescription.xml"].replace(b'version="0.1.0"', b'version="0.2.0"')

    result = merge(other_platform(tmp_path / "old", other_description))
    assert result.returncode != 0
    assert "CableRobotController.fmu: its modelDescription.xml differs" in result.stderr, result.stderr

    def clash(name, entries):
        if name == "CableRobotDrives.fmu":
            entries["binaries/linux64/CableRobotDrives.so"] = b"another build"

    result = merge(other_platform(tmp_path / "clash", clash))
    assert result.returncode != 0
    assert "binaries/linux64/CableRobotDrives.so clashes with the one already merged" in result.stderr, result.stderr


def test_the_release_workflow_is_valid_against_githubs_workflow_schema():
    tool = pathlib.Path(sys.executable).parent / "check-jsonschema"
    workflow = ROOT / ".github" / "workflows" / "release.yml"
    result = subprocess.run([str(tool), "--builtin-schema", "vendor.github-workflows", str(workflow)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    text = workflow.read_text()
    for platform in ("x86_64-linux", "x86_64-windows", "x86_64-darwin", "aarch64-darwin"):
        assert platform in text
    assert "cargo xtask fmu --merge" in text
    # Each platform's build makes its wheel and runs the paper loop from it in a fresh venv (issue 29).
    assert "cargo xtask wheel" in text and "wheel-${{ matrix.platform }}" in text and "cablesim.run(" in text
