"""A cablesim sweep on a Dask cluster whose workers share no file system with the client.

    from dask.distributed import Client
    import cablesim.dask
    runs, runs_csv = cablesim.dask.sweep("study.toml", Client("scheduler:8786"))

Each task carries what it needs: the spec's text (what it includes merged in) and the system's bytes (the SSP or
FMU the spec names), scattered once under a key made from their content, so that each worker receives each
system once, whichever study or client sends it. A worker writes the bytes into its own temporary folder (once
per system), runs its chunk of the runs with the wheel's library in its own process (no binary, no path shared
with the client) and returns that chunk's runs.csv; the client joins them into the runs.csv a local
`cablesim sweep` writes, byte for byte (a run's random values depend only on the seed and its index). Every
worker must have the same cablesim as the client: one that has another version refuses the task, saying so.
"""

import hashlib
import os
import pathlib
import socket
import tempfile

import cablesim
from cablesim import _native

__all__ = ["sweep", "prepare", "Job", "run_chunk"]


def _system_file(digest, suffix, data):
    """The system's bytes as a file in this worker's temporary folder, written once per content."""
    user = os.getuid() if hasattr(os, "getuid") else os.environ.get("USERNAME", "user")
    folder = pathlib.Path(tempfile.gettempdir()) / f"cablesim-systems-{user}"
    folder.mkdir(exist_ok=True)
    path = folder / f"{digest}{suffix}"
    if not path.exists():
        partial = folder / f"{digest}.{os.getpid()}.partial"
        partial.write_bytes(data)
        partial.replace(path)
    return path


def run_chunk(bounds, spec_text, system, expected_version, threads=1):
    """On a worker: runs `bounds` = (first, end) of the sweep whose spec is `spec_text`, its system `system` =
    (sha256, suffix, bytes), and returns that chunk's runs.csv text."""
    if cablesim.__version__ != expected_version:
        raise RuntimeError(
            f"worker {socket.gethostname()} (pid {os.getpid()}) has cablesim {cablesim.__version__}, the client "
            f"{expected_version}: install the same cablerobot wheel on every worker")
    digest, suffix, data = system
    local = _system_file(digest, suffix, data)
    with tempfile.TemporaryDirectory(prefix="cablesim-dask-") as work:
        spec = pathlib.Path(work) / "spec.toml"
        spec.write_text(spec_text)
        runs, _summary = _native.sweep(str(spec), system=str(local), threads=threads, runs=tuple(bounds))
    return runs


class Job:
    """A sweep made ready for a cluster: its spec's text, its run chunks and its system scattered to the cluster
    (read once from the client's disk, so that the client's copy may go). `run()` runs it."""

    def __init__(self, client, text, chunks, shipped, threads):
        self.client, self.text, self.chunks, self.shipped, self.threads = client, text, chunks, shipped, threads

    def run(self):
        """Runs every chunk on the workers; returns (runs, runs_csv) as `sweep` does."""
        futures = [self.client.submit(run_chunk, c, self.text, self.shipped, cablesim.__version__, self.threads,
                                      pure=False) for c in self.chunks]
        texts = self.client.gather(futures)
        header, rows = None, []
        for chunk in texts:
            first, _, rest = chunk.partition("\n")
            if header is None:
                header = first
            elif first != header:
                raise RuntimeError("the chunks' runs.csv headers differ: were the workers given the same system?")
            rows.append(rest)
        runs_csv = (header or "") + "\n" + "".join(rows)
        return cablesim._runs_table(runs_csv), runs_csv


def prepare(spec, client, *, system=None, chunk_size=None, threads=1):
    """Reads the sweep `spec` (a path on the client) and its system, and scatters the system's bytes to the
    `client`'s cluster under a key made from their content; returns the `Job` (see `sweep`)."""
    system = None if system is None else os.fspath(system)
    text = _native.resolved(os.fspath(spec), system=system)
    plan = _native.plan(os.fspath(spec), system=system)
    path = pathlib.Path(plan["system"])
    if not path.is_file():
        e = cablesim.FileError(f"{path}: the system must be one file (an .ssp or an .fmu) to be sent to the workers")
        e.path, e.headline = str(path), str(e)
        raise e
    data = path.read_bytes()
    digest = hashlib.sha256(data).hexdigest()
    total = plan["runs"]
    if chunk_size is None:
        workers = sum(client.nthreads().values()) or 1
        chunk_size = max(1, -(-total // (4 * workers)))
    chunks = [(a, min(a + chunk_size, total)) for a in range(0, total, chunk_size)]
    # Content-addressed: the same bytes scatter under the same key, so a worker that has them is not sent them
    # again.
    # (A list of one: scatter would send a tuple's items one by one.)
    [shipped] = client.scatter([(digest, path.suffix, data)], hash=True, broadcast=False)
    return Job(client, text, chunks, shipped, threads)


def sweep(spec, client, *, system=None, chunk_size=None, threads=1):
    """Runs the sweep `spec` (a path on the client) on the Dask `client`'s workers; returns (runs, runs_csv):
    runs.csv as a pandas DataFrame (a numpy structured array without pandas) and as its text, identical to a
    local `cablesim sweep`'s. `system` overrides the spec's; `chunk_size` runs go to one task (default: four
    tasks per worker thread); each task runs `threads` threads."""
    return prepare(spec, client, system=system, chunk_size=chunk_size, threads=threads).run()
