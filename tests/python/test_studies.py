"""What a study writes, checked from the outside: the metrics of a few runs of a robot study recomputed here with
numpy from the same runs' full CSVs (`cablesim run` with the row's values), the pass flags from the paper spec's
bounds, and summary.json's counts, fractions and quantiles from runs.csv."""

import csv
import json
import subprocess

import numpy as np
import pytest

from conftest import ROOT

STUDY = """
include = "{paper}"
system = "{ssp}"
stop = 7.0
stop_when = "diverged_at"
seed = 4
samples = 3

[[variant]]
name = "composite"
fixed = {{ "controller.corrective" = true }}

[[variant]]
name = "rigid"
fixed = {{ "controller.corrective" = false }}

[[parameter]]
name = "plant.m"
relative = true
distribution = "uniform"
low = 0.8
high = 1.2

[[parameter]]
name = "plant.K"
values = [600.0, 2000.0]
"""

ERRORS = ["controller.e_x", "controller.e_y", "controller.e_phi"]
TENSIONS = [f"plant.tension[{i}]" for i in range(1, 5)]


def read(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.fixture(scope="module")
def study(cablesim, cable_robot_ssp, tmp_path_factory):
    work = tmp_path_factory.mktemp("study")
    spec = work / "study.toml"
    spec.write_text(STUDY.format(paper=ROOT / "examples" / "paper" / "paper.toml", ssp=cable_robot_ssp))
    out = subprocess.run([cablesim, "sweep", str(spec), "--out", str(work / "out"), "--no-plots"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    header, rows = read(work / "out" / "runs.csv")
    return work, [dict(zip(header, r)) for r in rows], json.loads((work / "out" / "summary.json").read_text())


def full_run(cablesim, ssp, work, row):
    """The same run through `cablesim run`, to the study's stop time, every needed column recorded."""
    csv_path = work / f"run{row['index']}.csv"
    corrective = "true" if row["variant"] == "composite" else "false"
    args = [cablesim, "run", ssp, "--stop", "7", "--set", f"plant.m={row['plant.m']}", "--set", f"plant.K={row['plant.K']}",
            "--set", f"controller.corrective={corrective}", "--outputs", ",".join(ERRORS + TENSIONS), "--csv", str(csv_path)]
    out = subprocess.run(args, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    header, rows = read(csv_path)
    return {name: np.array([float(r[k]) for r in rows]) for k, name in enumerate(header)}


def test_each_metric_is_what_numpy_computes_from_the_full_run(cablesim, cable_robot_ssp, study):
    work, rows, _ = study
    for row in (rows[0], rows[4], rows[6], rows[10]):
        r = full_run(cablesim, cable_robot_ssp, work, row)
        e = np.stack([r[n] for n in ERRORS])
        past = np.nonzero(np.any(np.abs(e) > 0.1, axis=0))[0]
        # The study's run ends at the row where it diverged (its stop condition), metrics included.
        end = past[0] + 1 if len(past) else len(r["time"])
        t = r["time"][:end]
        window = t >= 5.0 - 1e-12
        got = lambda name: None if row[name] == "" else float(row[name])
        assert got("diverged_at") == (t[-1] if len(past) else None), row
        assert float(row["end_time"]) == t[-1]
        for axis, name in enumerate(ERRORS):
            suffix = name.split("_", 1)[1]
            values = e[axis, :end][window]
            if values.size == 0:
                assert got(f"max_e_{suffix}") is None and got(f"rms_e_{suffix}") is None, row
                continue
            assert got(f"max_e_{suffix}") == np.max(np.abs(values)), row
            assert got(f"rms_e_{suffix}") == pytest.approx(np.sqrt(np.mean(values ** 2)), rel=1e-14)
        tensions = np.stack([r[n][:end] for n in TENSIONS])
        assert got("min_tension") == tensions.min() and got("max_tension") == tensions.max()
        status = "stopped" if len(past) else "ok"
        assert row["status"] == status
        passes = (status == "ok" and got("max_e_x") <= 2e-3 and got("max_e_y") <= 5e-3 and got("max_e_phi") <= 5e-3
                  and got("min_tension") > 1.0)
        assert row["passes"] == ("1" if passes else "0"), row


def test_the_composite_law_keeps_every_plant_and_the_rigid_law_loses_every_one(study):
    _, rows, _ = study
    composite = [r for r in rows if r["variant"] == "composite"]
    rigid = [r for r in rows if r["variant"] == "rigid"]
    assert len(composite) == len(rigid) == 6
    assert all(r["status"] == "ok" and r["diverged_at"] == "" for r in composite)
    assert all(r["status"] == "stopped" and 1.5 < float(r["diverged_at"]) < 3.5 and r["passes"] == "0" for r in rigid)


def test_the_summary_counts_fractions_and_quantiles_are_those_of_runs_csv(study):
    _, rows, summary = study
    for variant, s in summary["variants"].items():
        mine = [r for r in rows if r["variant"] == variant]
        assert s["runs"] == len(mine)
        for status in ("ok", "stopped", "discarded", "failed"):
            assert s["status"][status] == sum(r["status"] == status for r in mine)
        passing = sum(r["passes"] == "1" for r in mine)
        assert s["passing"] == passing and s["fraction_passing"] == passing / len(mine)
        for metric, q in s["metrics"].items():
            values = np.array([float(r[metric]) for r in mine if r[metric] != ""])
            if values.size == 0:
                assert q is None, (variant, metric)
                continue
            assert q["measured"] == values.size
            for key, p in (("min", 0.0), ("p5", 0.05), ("p25", 0.25), ("median", 0.5), ("p75", 0.75), ("p95", 0.95), ("max", 1.0)):
                assert q[key] == pytest.approx(np.quantile(values, p), rel=1e-14, abs=1e-300), (variant, metric, key)
