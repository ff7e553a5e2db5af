"""A cablesim sweep on a Dask cluster.

`sweep(spec, client, out)` splits the runs of a sweep spec into chunks, runs `cablesim sweep SPEC --runs A..B
--no-plots` for each chunk on the workers (a dask.bag over the chunks, as fmpy's own parameter-variation example
does with its FMUs), and writes one `runs.csv` that is identical, byte for byte, to the one `cablesim sweep`
writes on one machine: a run's random values depend only on the seed and the run's index.

On a real cluster every worker needs the `cablesim` binary and the system the spec names (the SSP and its FMUs)
at the same paths, for example on a shared file system; the spec itself is sent to the workers as text, with what
it includes merged in and the system's path made absolute (`cablesim sweep SPEC --resolved`).
"""

import json
import os
import pathlib
import subprocess
import tempfile

import dask.bag

__all__ = ["count_runs", "resolved", "run_chunk", "sweep"]


def count_runs(spec, cablesim="cablesim"):
    """The number of runs of `spec` (checked by cablesim, which names any field that is wrong)."""
    result = subprocess.run([cablesim, "sweep", str(spec), "--dry-run"], capture_output=True, text=True)
    if result.returncode != 0:
        raise ValueError(result.stderr.strip())
    return json.loads(result.stdout)["runs"]


def resolved(spec, cablesim="cablesim"):
    """The text of `spec` as the workers get it: what it includes merged in, the system's path absolute."""
    result = subprocess.run([cablesim, "sweep", str(spec), "--resolved"], capture_output=True, text=True)
    if result.returncode != 0:
        raise ValueError(result.stderr.strip())
    return result.stdout


def run_chunk(bounds, spec_text, cablesim, threads):
    """On a worker: runs `bounds` = (A, B) of the sweep and returns that chunk's runs.csv text."""
    first, stop = bounds
    with tempfile.TemporaryDirectory(prefix="cablerobot-dask-") as work:
        spec = pathlib.Path(work) / "spec.toml"
        spec.write_text(spec_text)
        out = pathlib.Path(work) / "out"
        command = [cablesim, "sweep", str(spec), "--out", str(out), "--runs", f"{first}..{stop}", "--no-plots", "--threads", str(threads)]
        result = subprocess.run(command, capture_output=True, text=True)
        if result.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} failed on {os.uname().nodename}: {result.stderr.strip()}")
        return (out / "runs.csv").read_text()


def sweep(spec, client, out, cablesim="cablesim", chunk_size=None, threads=1):
    """Runs the sweep `spec` (a path) on the Dask `client`'s workers; writes and returns `out`/runs.csv.

    `chunk_size` runs go to one task (default: four tasks per worker thread, for balance, as diverging runs
    take longer); each task runs `threads` threads."""
    spec = pathlib.Path(spec)
    total = count_runs(spec, cablesim)
    if chunk_size is None:
        workers = sum(client.nthreads().values()) or 1
        chunk_size = max(1, -(-total // (4 * workers)))
    chunks = [(a, min(a + chunk_size, total)) for a in range(0, total, chunk_size)]
    bag = dask.bag.from_sequence(chunks, npartitions=len(chunks))
    texts = bag.map(run_chunk, resolved(spec, cablesim), cablesim, threads).compute(scheduler=client.get)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    header, rows = None, []
    for text in texts:
        first, _, rest = text.partition("\n")
        if header is None:
            header = first
        elif first != header:
            raise RuntimeError("the chunks' runs.csv headers differ: were the workers given the same system?")
        rows.append(rest)
    path = out / "runs.csv"
    partial = path.with_suffix(".partial")
    partial.write_text(header + "\n" + "".join(rows))
    partial.replace(path)
    return path
