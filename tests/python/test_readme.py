"""The README's examples, run as written: every `target/release/cablesim` line of its sh blocks, its fmpy snippet,
and the summary it says `cablesim paper` prints. They run in a scratch folder where `target` links to the build
and `A.fmu`, `B.fmu`, `Model.fmu` are copies of a third-party (pythonfmu) oscillator FMU."""

import os
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest

from test_master import HERE, libpython, read_csv

ROOT = pathlib.Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()


def blocks(language):
    """The text of each fenced block opened by ```language (``` alone for language "")."""
    found, current, opened = [], None, None
    for line in README.splitlines(keepends=True):
        if line.startswith("```"):
            if current is None:
                current, opened = [], line[3:].strip()
            else:
                if opened == language:
                    found.append("".join(current))
                current = None
        elif current is not None:
            current.append(line)
    return found


CABLESIM_LINES = [line for block in blocks("sh") for line in block.splitlines() if line.startswith("target/release/cablesim ")]


@pytest.fixture(scope="module")
def scratch(tmp_path_factory, cablesim):
    """A folder where the README's relative paths resolve: target/ is the build's, *.fmu are oscillators."""
    folder = tmp_path_factory.mktemp("readme")
    os.symlink(ROOT / "target", folder / "target")
    os.symlink(ROOT / "examples", folder / "examples")
    build = tmp_path_factory.mktemp("pythonfmu")
    subprocess.run([str(pathlib.Path(sys.executable).parent / "pythonfmu"), "build", "-f", str(HERE / "models" / "Oscillator.py"),
                    "-d", str(build)], check=True, capture_output=True)
    for name in ("A.fmu", "B.fmu", "Model.fmu"):
        shutil.copy(build / "Oscillator.fmu", folder / name)
    return folder


def run_line(line, folder, preload=False):
    env = dict(os.environ, PATH=f"{pathlib.Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    if preload:
        lib = libpython()
        assert lib is not None and lib.exists(), "this Python has no shared libpython; pythonfmu FMUs need one"
        env["LD_PRELOAD"] = str(lib)
    return subprocess.run(["bash", "-c", line], cwd=folder, capture_output=True, text=True, env=env)


def test_the_readme_has_the_examples_this_test_runs():
    assert len(CABLESIM_LINES) == 7, CABLESIM_LINES
    assert any("--step-of" in line for line in CABLESIM_LINES)
    assert any("A.fmu B.fmu" in line for line in CABLESIM_LINES)
    assert any(" sweep " in line for line in CABLESIM_LINES)
    assert len(blocks("python")) == 2


@pytest.mark.parametrize("line", CABLESIM_LINES)
def test_each_cablesim_line_runs_as_written(scratch, line):
    # The A.fmu/B.fmu placeholders are pythonfmu FMUs here, which need libpython: the README says to preload it.
    result = run_line(line, scratch, preload=" A.fmu " in line)
    assert result.returncode == 0, f"{line}\n{result.stderr}"
    if "--csv drives.csv" in line:
        header, rows = read_csv(scratch / "drives.csv")
        assert header == ["time", "controller.e_y", "drives.voltage[2]"] and len(rows) == 200001
        # The controller at 2 ms: its error output moves only every 20 base steps.
        moved = np.nonzero(np.diff(rows[:, 1]))[0]
        assert len(moved) > 100 and np.all(moved % 20 == 0), moved[:5]
    if " sweep " in line:
        runs = (scratch / "out" / "monte_carlo" / "runs.csv").read_text().splitlines()
        assert len(runs) == 1001
    if "--csv coupled.csv" in line:
        header, rows = read_csv(scratch / "coupled.csv")
        assert header == ["time", "A.x", "B.x"]
        assert rows[-1, 0] == 10.0
        # The connection drives B with A's position: without it B swings differently.
        alone = run_line(line.replace("--connect A.x=B.F ", "").replace("coupled.csv", "alone.csv"), scratch, preload=True)
        assert alone.returncode == 0, alone.stderr
        _, uncoupled = read_csv(scratch / "alone.csv")
        assert abs(rows[:, 2] - uncoupled[:, 2]).max() > 0.1


def test_the_paper_summary_is_what_the_readme_shows(scratch):
    shown = next(b for b in blocks("") if b.startswith("Fig. 2,"))
    result = run_line("target/release/cablesim paper --ssp target/fmu/CableRobot.ssp --out out/paper", scratch)
    assert result.returncode == 0, result.stderr
    assert result.stdout == shown


def test_the_fmpy_snippet_runs_as_written(scratch):
    result = subprocess.run([sys.executable, "-c", blocks("python")[0]], cwd=scratch, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    y = float(result.stdout.strip().strip("[]"))
    assert abs(y - 0.4) < 2e-3, y


def test_the_dask_snippet_runs_as_written_and_matches_the_local_sweep(scratch):
    result = subprocess.run([sys.executable, "-c", blocks("python")[1]], cwd=scratch, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    dask_runs = (scratch / "out" / "monte_carlo_dask" / "runs.csv").read_text()
    local = subprocess.run(["bash", "-c", next(l for l in CABLESIM_LINES if " sweep " in l) + " --no-plots --threads 2"], cwd=scratch,
                           capture_output=True, text=True)
    assert local.returncode == 0, local.stderr
    assert dask_runs == (scratch / "out" / "monte_carlo" / "runs.csv").read_text()
