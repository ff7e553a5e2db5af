"""The README's examples, run as written: every `target/release/cablesim` line of its sh blocks, its fmpy snippet,
its Dask snippet, and the summary it says `cargo xtask paper` prints. The cablesim lines run in a scratch folder
where `target` and `examples` link to the project's (the sensor system built there first, as the README says)."""

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from conftest import TARGET
from test_master import read_csv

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
    """A folder where the README's relative paths resolve: target/ is the build's, examples/ the project's."""
    folder = tmp_path_factory.mktemp("readme")
    os.symlink(TARGET, folder / "target")
    os.symlink(ROOT / "examples", folder / "examples")
    # The README builds the sensor system before its --preload line.
    subprocess.run([sys.executable, str(ROOT / "examples" / "sensors" / "make_system.py"), "--out", str(TARGET / "fmu"),
                    "--drives", str(TARGET / "fmu" / "CableRobotWithDrives.ssp")], check=True, capture_output=True)
    return folder


def run_line(line, folder):
    # `python3` in the README's lines is the venv's (the one that built the sensor FMU).
    env = dict(os.environ, PATH=f"{pathlib.Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    return subprocess.run(["bash", "-c", line], cwd=folder, capture_output=True, text=True, env=env)


def test_the_readme_has_the_examples_this_test_runs():
    assert len(CABLESIM_LINES) == 17, CABLESIM_LINES
    assert sum(" linearize " in line for line in CABLESIM_LINES) == 3
    assert any("target/fmu/fmi3/" in line and "--connect controller.u=plant.u" in line for line in CABLESIM_LINES)
    assert any("--model-exchange" in line for line in CABLESIM_LINES)
    assert any("--solver bdf" in line for line in CABLESIM_LINES)
    assert any("--step-of" in line for line in CABLESIM_LINES)
    assert any("MassSpring.fmu target/fmu/examples/MassSpring.fmu" in line for line in CABLESIM_LINES)
    assert sum(" sweep " in line for line in CABLESIM_LINES) == 4
    assert any(line.startswith("target/release/cablesim info ") for line in CABLESIM_LINES)
    assert len(blocks("python")) == 4
    # Every file a README line names is one the reader has (or builds with the two commands and the sensor script).
    for line in CABLESIM_LINES:
        for word in line.split():
            if word.endswith((".fmu", ".ssp", ".toml")):
                assert (ROOT / word).exists() or word.startswith("target/"), word


@pytest.mark.parametrize("line", CABLESIM_LINES)
def test_each_cablesim_line_runs_as_written(scratch, line):
    result = run_line(line, scratch)
    assert result.returncode == 0, f"{line}\n{result.stderr}"
    if line.startswith("target/release/cablesim info "):
        assert "component plant: " in result.stdout and "plant.tension[4]" in result.stdout, result.stdout[:2000]
    if "--csv r.csv" in line:
        header, _ = read_csv(scratch / "r.csv")
        assert header == ["time"] + [f"plant.tension[{i}]" for i in range(1, 5)] + [f"controller.e_{a}" for a in ("x", "y", "phi")]
    if "--csv fmi3.csv" in line:
        header, rows = read_csv(scratch / "fmi3.csv")
        assert header == ["time"] + [f"plant.tension[{i}]" for i in range(1, 5)] + [f"controller.u[{i}]" for i in range(1, 5)]
        assert len(rows) == 20001 and rows[:, 1:5].min() > 1.0
    if "mass_spring/study.toml" in line:
        runs = (scratch / "out" / "mass_spring" / "runs.csv").read_text().splitlines()
        assert len(runs) == 37 and (scratch / "out" / "mass_spring" / "heatmap_nominal_b_max.png").exists()
    if "--csv drives.csv" in line:
        header, rows = read_csv(scratch / "drives.csv")
        assert header == ["time", "controller.e_y", "drives.voltage[2]"] and len(rows) == 200001
        # The controller at 2 ms: its error output moves only every 20 base steps.
        moved = np.nonzero(np.diff(rows[:, 1]))[0]
        assert len(moved) > 100 and np.all(moved % 20 == 0), moved[:5]
    if " linearize " in line:
        out = scratch / line.split("--out ")[1].split()[0]
        summary = json.loads((out / "linearization.json").read_text())
        # What the README says of each: the composite law stable, the rigid law alone not, the 20 ms loop inside.
        assert summary["verdict"]["stable"] == ("corrective=false" not in line), summary["verdict"]
        if "--bode" in line:
            assert "verdict: stable" in result.stdout and (out / "bode.png").exists()
        if "--sampled" in line:
            assert summary["period"] == 0.02 and abs(summary["verdict"]["abscissa"] - 0.998372151) < 1e-8
    if "monte_carlo.toml" in line:
        runs = (scratch / "out" / "monte_carlo" / "runs.csv").read_text().splitlines()
        assert len(runs) == 1001
    if "--csv coupled.csv" in line:
        header, rows = read_csv(scratch / "coupled.csv")
        assert header == ["time", "a.x", "b.x"]
        assert rows[-1, 0] == 10.0
        # The connection drives b with a's position: without it b swings differently.
        alone = run_line(line.replace("--connect a.x=b.F ", "").replace("coupled.csv", "alone.csv"), scratch)
        assert alone.returncode == 0, alone.stderr
        _, uncoupled = read_csv(scratch / "alone.csv")
        assert abs(rows[:, 2] - uncoupled[:, 2]).max() > 0.1


def test_the_paper_summary_is_what_the_readme_shows():
    """`cargo xtask paper`, the main job, run as the README says (in the project, into out/paper): it prints the
    summary the README shows after the FMUs it wrote, and writes every file the summary lists."""
    shown = next(b for b in blocks("") if b.startswith("Fig. 2,"))
    cargo = os.environ.get("CARGO", "cargo")
    result = subprocess.run([cargo, "xtask", "paper"], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    packaging, summary = result.stdout.split("Fig. 2,", 1)
    assert all(line.startswith("wrote ") and line.endswith((".fmu", ".ssp", ".toml")) for line in packaging.splitlines()), packaging
    assert "Fig. 2," + summary == shown
    for line in shown.splitlines():
        if "wrote " in line:
            path = ROOT / line.split("wrote ", 1)[1]
            assert path.stat().st_size > 1000, path


def test_the_fmpy_snippet_runs_as_written(scratch):
    result = subprocess.run([sys.executable, "-c", blocks("python")[0]], cwd=scratch, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    y = float(result.stdout.strip().strip("[]"))
    assert abs(y - 0.4) < 2e-3, y


def test_the_model_exchange_snippet_runs_as_written_and_agrees_with_the_cs_plant(scratch):
    from fmpy import simulate_fmu

    result = subprocess.run([sys.executable, "-c", blocks("python")[1]], cwd=scratch, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    y = float(result.stdout.strip().splitlines()[-1])
    cs = simulate_fmu(str(scratch / "target/fmu/CableRobotPlant.fmu"), stop_time=1.0, output=["y"])
    assert abs(y - cs["y"][-1]) < 1e-6, (y, cs["y"][-1])


def test_the_fmi3_snippet_runs_as_written_and_holds_the_start_tensions(scratch):
    result = subprocess.run([sys.executable, "-c", blocks("python")[2]], cwd=scratch, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    y, *tensions = [float(v) for v in result.stdout.strip().strip("[]").split(",")]
    assert abs(y) < 1e-9 and min(tensions) > 1.0, result.stdout


def test_the_dask_snippet_runs_as_written_and_matches_the_local_sweep(scratch):
    result = subprocess.run([sys.executable, "-c", blocks("python")[3]], cwd=scratch, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    dask_runs = (scratch / "out" / "monte_carlo_dask" / "runs.csv").read_text()
    local = subprocess.run(["bash", "-c", next(l for l in CABLESIM_LINES if "monte_carlo.toml" in l) + " --no-plots --threads 2"], cwd=scratch,
                           capture_output=True, text=True)
    assert local.returncode == 0, local.stderr
    assert dask_runs == (scratch / "out" / "monte_carlo" / "runs.csv").read_text()
