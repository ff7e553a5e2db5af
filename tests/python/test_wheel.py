"""The cablerobot wheel (`cargo xtask wheel`, built by the test command before pytest), installed into a fresh venv
that has only it, fmpy, Dask and tqdm (no checkout on its path, no Rust), used from a folder outside the checkout: the
README's Python examples (its `py` blocks) run as written; `cablesim.run` equals the `cablesim run` command line
to the last bit, co-simulated and as model exchange, and `cablesim.sweep` writes what `cablesim sweep` writes;
bad input raises the exception class with its facts and writes nothing; the GIL is released while a run goes, its
progress is reported, and Ctrl-C stops it cleanly; a Dask sweep whose workers are sent the system's bytes (the
client's copy removed before they run) equals the local one, and a worker of another version is refused."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from conftest import TARGET
from test_readme import blocks

WHEELS = TARGET / "wheels"


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    wheels = sorted(WHEELS.glob("cablerobot-*-cp39-abi3-*.whl"))
    if len(wheels) != 1:
        pytest.fail(f"{WHEELS}: {len(wheels)} cablerobot wheels: run `cargo xtask wheel` (the test command does)")
    root = tmp_path_factory.mktemp("wheel-venv")
    subprocess.run([sys.executable, "-m", "venv", str(root / "venv")], check=True)
    python = root / "venv" / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", str(wheels[0]),
                    "fmpy>=0.3.32,<0.4", "dask[distributed]>=2024.1", "tqdm"], check=True)
    return python


@pytest.fixture
def outside(tmp_path):
    """An empty folder outside the checkout to run in."""
    folder = tmp_path / "work"
    folder.mkdir()
    return folder


def python_in(venv, code, cwd, timeout=300):
    env = {"PATH": os.environ["PATH"], "HOME": os.environ.get("HOME", str(cwd)), "LANG": "C.UTF-8"}
    return subprocess.run([str(venv), "-c", textwrap.dedent(code)], cwd=cwd, capture_output=True, text=True,
                          env=env, timeout=timeout)


def test_the_readme_python_examples_run_in_a_fresh_venv_with_only_the_wheel(venv, outside):
    examples = blocks("py")
    assert len(examples) == 5
    where = python_in(venv, "import cablesim, cablerobot; print(cablesim.__file__); print(cablerobot.__file__)", outside)
    assert where.returncode == 0, where.stderr
    assert all("site-packages" in line for line in where.stdout.split()), where.stdout
    for example in examples:
        result = python_in(venv, example, outside)
        assert result.returncode == 0, f"{example}\n{result.stderr}"
    assert sorted(os.listdir(outside)) == [], "the examples write nothing"


def read_cli_csv(path):
    lines = pathlib.Path(path).read_text().splitlines()
    names = [n.strip('"') for n in lines[0].split(",")]
    return names, np.array([[float(v) for v in line.split(",")] for line in lines[1:]])


@pytest.mark.parametrize("options, args", [
    ({}, []),
    ({"stop": 2.0, "model_exchange": ["plant", "controller"], "tolerance": 1e-8},
     ["--stop", "2.0", "--model-exchange", "plant,controller", "--tolerance", "1e-8"]),
])
def test_cablesim_run_equals_the_command_line_to_the_last_bit(venv, outside, cablesim, options, args):
    code = f"""
        import numpy as np, cablesim, cablerobot
        result, status = cablesim.run(cablerobot.ssp("CableRobot"), **{options!r})
        np.save("inprocess.npy", result)
        print(cablerobot.ssp("CableRobot"))
    """
    result = python_in(venv, code, outside)
    assert result.returncode == 0, result.stderr
    ssp = result.stdout.strip().splitlines()[-1]
    cli = subprocess.run([cablesim, "run", ssp, *args, "--csv", str(outside / "cli.csv")], capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    names, table = read_cli_csv(outside / "cli.csv")
    ours = np.load(outside / "inprocess.npy")
    assert list(ours.dtype.names) == names
    for k, name in enumerate(names):
        assert np.array_equal(ours[name], table[:, k]), name


def test_cablesim_sweep_gives_what_the_command_line_writes(venv, outside, cablesim):
    code = """
        import cablesim, cablerobot
        from cablesim import _native
        runs, summary = _native.sweep(cablerobot.spec("kntu_planar_figures"), threads=2)
        open("runs.csv", "w").write(runs)
        print(cablerobot.spec("kntu_planar_figures"))
    """
    result = python_in(venv, code, outside)
    assert result.returncode == 0, result.stderr
    spec = result.stdout.strip().splitlines()[-1]
    cli = subprocess.run([cablesim, "sweep", spec, "--out", str(outside / "out"), "--no-plots"], capture_output=True,
                         text=True)
    assert cli.returncode == 0, cli.stderr
    assert (outside / "runs.csv").read_bytes() == (outside / "out" / "runs.csv").read_bytes()


def test_cablesim_linearize_gives_what_the_command_line_writes(venv, outside, cablesim):
    """The paper loop linearized in-process equals `cablesim linearize`'s linearization.json (every matrix to the
    bit), its matrices numpy arrays named as the JSON names them; a wrong input name raises OptionError."""
    code = """
        import json, numpy as np, cablesim, cablerobot
        l = cablesim.linearize(cablerobot.ssp("CableRobot"), at=2.0, inputs=["plant.Td"], outputs=["plant.y"],
                               sampled=["controller"])
        assert l["A"].shape == (17, 17) and l["B"].shape == (17, 3) and l["C"].shape == (1, 17), l["A"].shape
        assert l["verdict"]["stable"] and l["period"] == 1e-3 and "verdict: stable" in l["summary"]
        assert np.all(np.abs(l["eigenvalues"]) < 1), l["eigenvalues"]
        np.save("A.npy", l["A"]); np.save("B.npy", l["B"])
        try:
            cablesim.linearize(cablerobot.ssp("CableRobot"), outputs=["plant.yy"])
        except cablesim.OptionError as e:
            assert e.option == "--outputs" and "did you mean" in str(e), str(e)
        else:
            raise AssertionError("no error")
        print(cablerobot.ssp("CableRobot"))
    """
    result = python_in(venv, code, outside)
    assert result.returncode == 0, result.stderr
    ssp = result.stdout.strip().splitlines()[-1]
    cli = subprocess.run([cablesim, "linearize", ssp, "--at", "2", "--inputs-of", "plant.Td", "--outputs", "plant.y",
                          "--sampled", "controller", "--out", str(outside / "cli")], capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    written = json.loads((outside / "cli" / "linearization.json").read_text())
    assert np.array_equal(np.load(outside / "A.npy"), np.array(written["A"]))
    assert np.array_equal(np.load(outside / "B.npy"), np.array(written["B"]))


def test_bad_input_raises_the_class_that_keeps_the_facts_and_writes_nothing(venv, outside):
    code = """
        import numpy as np, cablesim, cablerobot
        ssp = cablerobot.ssp("CableRobot")

        def refused(cls, **kwargs):
            try:
                cablesim.run(kwargs.pop("system", ssp), **kwargs)
            except cls as e:
                assert isinstance(e, cablesim.CablesimError) and e.headline, e
                return e
            raise AssertionError(f"{kwargs} was not refused with {cls.__name__}")

        e = refused(cablesim.CablesimError, parameters={"plant.KK": 1.0})
        assert "has no variable KK" in str(e) and "did you mean K" in str(e), e
        e = refused(cablesim.FmuError, parameters={"plant.m": -1.0}, stop=0.1)
        assert e.instance == "plant" and e.function.startswith("fmi2") and e.status == "Error", vars(e)
        assert any("m must be finite and > 0" in line for line in e.log), e.log
        e = refused(cablesim.OptionError, inputs={"time": np.array(["0", "1"]), "plant.u[1]": np.zeros(2)})
        assert e.option == "inputs" and e.value == "time" and "dtype" in str(e), e
        e = refused(cablesim.OptionError, inputs={"time": np.zeros(2), "plant.u[1]": np.zeros((2, 2))})
        assert e.option == "inputs" and "shape (2, 2)" in str(e), e
        e = refused(cablesim.OptionError, inputs={"plant.u[1]": np.zeros(2)})
        assert "the first column must be \\"time\\"" in str(e), e
        e = refused(cablesim.OptionError, step=-1.0)
        assert e.option == "step", vars(e)
        e = refused(cablesim.CablesimError, outputs=["plant.nothing"])
        assert "nothing" in str(e), e
        e = refused(cablesim.FileError, system="no/such.ssp")
        assert e.path == "no/such.ssp", vars(e)
        open("typo.toml", "w").write('system = "' + ssp + '"\\nstop = 1.0\\n[[metrc]]\\nname = "x"\\n')
        try:
            cablesim.sweep("typo.toml")
            raise AssertionError("a spec with a typo was run")
        except cablesim.SpecError as e:
            assert e.file.endswith("typo.toml") and "metrc" in str(e), vars(e)
        import os
        os.remove("typo.toml")
        print("all refused")
    """
    result = python_in(venv, code, outside)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().endswith("all refused")
    assert sorted(os.listdir(outside)) == [], "a refused run writes nothing"


def test_a_run_releases_the_gil_reports_progress_and_a_raising_callback_stops_it(venv, outside):
    code = """
        import threading, cablesim, cablerobot
        ssp = cablerobot.ssp("CableRobot")
        seen, counted = [], [0]
        done = threading.Event()
        def count():
            while not done.is_set():
                counted[0] += 1
        counter = threading.Thread(target=count)
        counter.start()
        result, status = cablesim.run(ssp, stop=200.0, outputs=["plant.y"], progress=lambda t, f: seen.append(f))
        done.set()
        counter.join()
        assert status["complete"] and len(result) == 200001
        assert len(seen) > 10 and seen == sorted(seen) and 0.0 < seen[0] and seen[-1] <= 1.0, seen[:5]
        assert counted[0] > 100000, f"the other thread ran {counted[0]} times: was the GIL held?"

        class Stop(Exception):
            pass
        def stop(t, f):
            if t > 1.0:
                raise Stop(t)
        try:
            cablesim.run(ssp, stop=200.0, outputs=["plant.y"], progress=stop)
            raise AssertionError("the run went on")
        except Stop:
            pass
        again, status = cablesim.run(ssp, stop=1.0, outputs=["plant.y"])
        assert status["complete"] and len(again) == 1001
        print("ok")
    """
    result = python_in(venv, code, outside)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"


def test_ctrl_c_stops_a_run_cleanly_and_the_next_run_works(venv, outside):
    # Python leaves SIGINT ignored where it was ignored when it started (a process started in the background by
    # a non-interactive shell, as CI may start the tests): the script installs Python's own handler, as an
    # interactive interpreter and a Jupyter kernel have it.
    code = """
        import signal, sys, cablesim, cablerobot
        signal.signal(signal.SIGINT, signal.default_int_handler)
        ssp = cablerobot.ssp("CableRobot")
        print("started", flush=True)
        try:
            cablesim.run(ssp, stop=100000.0, outputs=["plant.y"])
            print("finished?!", flush=True)
        except KeyboardInterrupt as e:
            print("interrupted:", e, flush=True)
        result, status = cablesim.run(ssp, stop=1.0, outputs=["plant.y"])
        print("again", status["complete"], len(result), flush=True)
    """
    env = {"PATH": os.environ["PATH"], "HOME": os.environ.get("HOME", str(outside))}
    process = subprocess.Popen([str(venv), "-c", textwrap.dedent(code)], cwd=outside, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, env=env)
    assert process.stdout.readline().strip() == "started"
    time.sleep(1.5)
    began = time.monotonic()
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=60)
    assert process.returncode == 0, err
    assert out.startswith("interrupted: interrupted"), out
    assert "again True 1001" in out, out
    assert time.monotonic() - began < 10, "the run stopped at its next check, not at its end"


def test_a_dask_sweep_sends_the_system_to_workers_that_cannot_see_it_and_equals_the_local_one(venv, outside):
    script = outside / "dask_sweep.py"
    script.write_text(textwrap.dedent("""
        import pathlib, shutil, sys, tempfile
        import cablesim, cablesim.dask, cablerobot
        from cablesim import _native
        from dask.distributed import Client, LocalCluster

        if __name__ == "__main__":
            # The study and its system in a folder of the client's, which is removed once the job is prepared:
            # no worker can open the path the spec names.
            mine = pathlib.Path(tempfile.mkdtemp(prefix="client-only-"))
            shutil.copy(cablerobot.ssp("kntu_planar"), mine / "kntu_planar.ssp")
            for name in ("kntu_planar", "kntu_planar_figures"):
                shutil.copy(cablerobot.spec(name), mine / f"{name}.toml")
            spec = mine / "kntu_planar_figures.toml"
            local, _ = _native.sweep(str(spec), threads=1)
            workers = pathlib.Path(tempfile.mkdtemp(prefix="workers-"))
            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, local_directory=str(workers),
                              dashboard_address=None) as cluster, Client(cluster) as client:
                job = cablesim.dask.prepare(spec, client, chunk_size=1)
                again = cablesim.dask.prepare(spec, client, chunk_size=1)
                assert job.shipped.key == again.shipped.key, "the same bytes, the same key"
                shutil.rmtree(mine)
                runs, runs_csv = job.run()
                assert runs_csv == local, (runs_csv, local)
                assert list(runs["variant"]) == ["rigid", "composite"]
                client.run(lambda: setattr(__import__("cablesim"), "__version__", "0.0.0-other"))
                try:
                    again.run()
                    raise AssertionError("a worker of another version ran the job")
                except RuntimeError as e:
                    assert "has cablesim 0.0.0-other, the client " + cablesim.__version__ in str(e), e
            print("dask ok")
    """))
    result = subprocess.run([str(venv), str(script)], cwd=outside, capture_output=True, text=True, timeout=600,
                            env={"PATH": os.environ["PATH"], "HOME": os.environ.get("HOME", str(outside))})
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.strip().endswith("dask ok"), result.stdout


def test_progress_true_draws_a_tqdm_bar_and_a_sweep_reports_each_finished_run(venv, outside):
    code = """
        import cablesim, cablerobot
        result, status = cablesim.run(cablerobot.ssp("CableRobot"), stop=100.0, outputs=["plant.y"], progress=True)
        assert status["complete"]
        seen = []
        runs, summary = cablesim.sweep(cablerobot.spec("kntu_planar_figures"), threads=1,
                                       progress=lambda done, total: seen.append((done, total)))
        assert seen and seen[-1] == (2, 2) and all(t == 2 for _, t in seen), seen
        assert [d for d, _ in seen] == sorted(d for d, _ in seen), seen
        print("ok")
    """
    result = python_in(venv, code, outside)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"
    assert "%" in result.stderr and "t = " in result.stderr, result.stderr[-500:]
