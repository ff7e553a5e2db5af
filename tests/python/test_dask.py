"""The Dask package: a sweep split into chunks on a LocalCluster of two worker processes gathers a runs.csv
identical, byte for byte, to `cablesim sweep` on one machine."""

import subprocess

import pytest
from dask.distributed import Client, LocalCluster

import cablerobot_dask
from conftest import ROOT

SPEC = """
include = "{paper}"
system = "{ssp}"
stop = 6.0
stop_when = "diverged_at"
seed = 5
samples = 5

[[variant]]
name = "composite"
fixed = {{ "controller.corrective" = true }}

[[variant]]
name = "rigid"
fixed = {{ "controller.corrective" = false }}

[[parameter]]
name = "plant.Iz"
relative = true
distribution = "uniform"
low = 0.8
high = 1.2

[[parameter]]
name = "plant.K"
values = [700.0, 1400.0]
"""


@pytest.fixture(scope="module")
def client():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(cluster) as c:
        yield c


def test_a_dask_sweep_equals_the_local_one(cablesim, cable_robot_ssp, client, tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC.format(paper=ROOT / "examples" / "paper" / "paper.toml", ssp=cable_robot_ssp))
    assert cablerobot_dask.count_runs(spec, cablesim) == 20
    local = subprocess.run([cablesim, "sweep", str(spec), "--out", str(tmp_path / "local"), "--no-plots"], capture_output=True, text=True)
    assert local.returncode == 0, local.stderr
    path = cablerobot_dask.sweep(spec, client, tmp_path / "dask", cablesim=cablesim, chunk_size=3)
    assert path.read_text() == (tmp_path / "local" / "runs.csv").read_text()
    assert len(path.read_text().splitlines()) == 21


def test_a_bad_spec_fails_before_anything_is_sent(cablesim, client, tmp_path):
    spec = tmp_path / "bad.toml"
    spec.write_text("sampels = 3\n")
    with pytest.raises(ValueError, match="sampels"):
        cablerobot_dask.sweep(spec, client, tmp_path / "out", cablesim=cablesim)
