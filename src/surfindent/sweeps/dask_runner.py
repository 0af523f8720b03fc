"""Run a sweep's scenario processes on dask.distributed: locally or through a running scheduler.

Each run is its own YADE process, ``<Debian's python3> scripts/<scenario>.py <args> --out
<DIR/name.h5> --force`` (YADE's scene is a singleton; started from python3, not through
the ``yade`` launcher, so the run opens no port). dask places the runs on its workers; this
module adds what dask does not give:

- **resume**: a run whose file is complete and was made with the same arguments (those in
  :data:`IGNORED` aside: they change a result by round-off at most) is skipped (:func:`resume_state`); one
  made with other arguments is a conflict the caller decides on;
- **atomic results**: the scenarios write their HDF5 file under a temporary name and rename
  it when complete, so a killed run leaves no file that looks finished;
- **locks**: a run being computed is marked by ``<name>.lock`` (host and process id), so two
  sweeps sharing a folder do not compute a run twice; a lock of a dead process on this
  host is taken over;
- **failures**: a failed run is reported with the end of its log (``<name>.log``, beside its
  file) and the others go on;
- **progress**: a line per finished run with runs done, failed, left and the time left.

The local cluster (:func:`local_client`) runs its scheduler and workers as threads of this
process, talking through memory (dask's ``inproc`` transport); dask's status pages are bound
to 127.0.0.1. With an address (:func:`remote_client`) the runs go to a ``dask scheduler``
whose workers may be on other machines: they need this repository and the output folder at
the same paths (a shared folder) and ``src/`` on their PYTHONPATH.
"""
import contextlib
import os
import shlex
import socket
import subprocess
import sys
import time
from dataclasses import dataclass
from typing import Iterator

from ..io.hdf5 import command_line, is_complete

# do not change what a run computes, beyond the round-off that the thread count and the checkpoint steps bring
# in and the granular dynamics amplify (0.02-0.4 % in force and I_V: surfindent.dem.checkpoint)
IGNORED = {"--out": 1, "--force": 0, "--threads": 1, "--quiet": 0,
           "--checkpoint-every": 1, "--checkpoint-dir": 1, "--keep-checkpoint": 0}
LOG_TAIL = 3                                                          # lines of a failed run's log shown


@dataclass
class SweepRun:
    """One scenario process of a sweep.

    Attributes
    ----------
    name : str
    script : str
        Path of ``scripts/<scenario>.py``.
    args : list of str
        Its arguments (a subcommand first if it has one), without ``--out``.
    path : str
        The HDF5 file it writes; its log and lock are beside it.
    """
    name: str
    script: str
    args: list
    path: str

    @property
    def log(self) -> str:
        """The run's log file (its standard output and error)."""
        return self.path[:-3] + ".log"

    def command(self, python: str = sys.executable) -> list:
        """The run's command line.

        Parameters
        ----------
        python : str, optional
            The interpreter (default this one: Debian's, which the scripts insist on).

        Returns
        -------
        list of str
        """
        return [python, self.script, *self.args, "--out", self.path, "--force"]


def option_map(args) -> dict:
    """Command-line arguments as ``{option: values}``, without those that do not change the result.

    Parameters
    ----------
    args : sequence of str
        Leading words before the first option (a subcommand) are kept under ``""``.

    Returns
    -------
    dict
        ``--out``, ``--force``, ``--threads``, ``--quiet`` and the checkpoint options are left out.
    """
    out, key = {"": ()}, ""
    for a in args:
        if a.startswith("--"):
            key = a
            out[key] = ()
        else:
            out[key] += (_number(a),)
    return {k: v for k, v in out.items() if k not in IGNORED}


def _number(word):
    """A number in one spelling (``7e+01`` and ``70`` are the same value); other words unchanged."""
    try:
        return repr(float(word))
    except ValueError:
        return word


def resume_state(run: SweepRun) -> str:
    """What to do with a run, judged from its file.

    Parameters
    ----------
    run : SweepRun

    Returns
    -------
    str
        ``"todo"`` (no complete file), ``"done"`` (complete, same arguments) or
        ``"conflict: <what differs>"`` (complete, made with other arguments).
    """
    if not is_complete(run.path):
        return "todo"
    stored = command_line(run.path)
    old, new = option_map(stored[1:] if stored else []), option_map(run.args)
    if old == new:
        return "done"
    diff = sorted(set(old.items()) ^ set(new.items()))
    keys = sorted({k for k, _ in diff})
    return "conflict: " + ", ".join(f"{k or 'subcommand'} {' '.join(old.get(k, ('(absent)',)))} in the file, "
                                    f"{' '.join(new.get(k, ('(absent)',)))} in the table" for k in keys)


def _claim(run):
    """Take the run's lock; None when a live process (or one on another host) holds it."""
    lock = run.path[:-3] + ".lock"
    host = socket.gethostname()
    try:
        with open(lock) as f:
            words = f.read().split()
        owner, pid = words if len(words) == 2 else (host, words[0])     # an older lock holds the PID only
        if owner != host:
            return None                  # cannot tell whether it lives: leave the run to it
        os.kill(int(pid), 0)
        return None
    except (OSError, ValueError):
        pass                             # no lock, or a stale one of a killed sweep on this host
    with open(lock, "w") as f:
        f.write(f"{host} {os.getpid()}\n")
    return lock


def run_one(run: SweepRun) -> dict:
    """Run one scenario process (this is what a dask worker executes).

    Parameters
    ----------
    run : SweepRun

    Returns
    -------
    dict
        ``name``, ``status`` (``"ok"``, ``"skipped"``: done or running elsewhere, or
        ``"failed"``), ``seconds`` (wall time of the process [s]), ``error`` (exit status and
        the end of the log, or None), ``worker`` (the dask worker's address, None outside dask).
    """
    result = dict(name=run.name, status="skipped", seconds=0.0, error=None, worker=_worker_address())
    if resume_state(run) == "done":
        return result
    os.makedirs(os.path.dirname(run.path), exist_ok=True)
    lock = _claim(run)
    if lock is None:
        return result
    try:
        start = time.time()
        with open(run.log, "w") as f:
            rc = subprocess.run(run.command(), stdout=f, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL).returncode
        result["seconds"] = time.time() - start
        if rc == 0 and is_complete(run.path):
            result["status"] = "ok"
        else:
            with open(run.log, errors="replace") as f:
                tail = [line.rstrip() for line in f.readlines()[-LOG_TAIL:]]
            result.update(status="failed", error=f"exit status {rc}; {run.log} ends: " + " | ".join(tail))
    finally:
        os.remove(lock)
    return result


def _worker_address():
    from distributed import get_worker
    try:
        return get_worker().address
    except ValueError:                   # not in a dask worker
        return None


@contextlib.contextmanager
def local_client(jobs: int) -> Iterator:
    """A dask client of a cluster inside this process: ``jobs`` workers of one thread each.

    Parameters
    ----------
    jobs : int
        Runs at a time.

    Yields
    ------
    distributed.Client
    """
    from distributed import Client, LocalCluster
    with LocalCluster(n_workers=jobs, threads_per_worker=1, processes=False, dashboard_address="127.0.0.1:0",
                      worker_dashboard_address="127.0.0.1:0") as cluster, Client(cluster) as client:
        yield client


TLS_SETTINGS = ("ca-file", "client.cert", "client.key")      # under distributed.comm.tls in dask's configuration


def missing_tls_settings(address: str) -> list:
    """The TLS settings a ``tls://`` address needs that dask's configuration lacks.

    Parameters
    ----------
    address : str

    Returns
    -------
    list of str
        Their environment variables (``DASK_DISTRIBUTED__COMM__TLS__CA_FILE``, …); empty for
        another protocol or when all are set.
    """
    if not address.startswith("tls://"):
        return []
    import dask
    import distributed  # noqa: F401  (loads distributed's configuration)
    return ["DASK_DISTRIBUTED__COMM__TLS__" + s.replace(".", "__").replace("-", "_").upper()
            for s in TLS_SETTINGS if not dask.config.get(f"distributed.comm.tls.{s}", None)]


@contextlib.contextmanager
def remote_client(address: str) -> Iterator:
    """A dask client of a running scheduler (``tcp://host:8786``; ``tls://…`` with dask's TLS settings).

    Parameters
    ----------
    address : str

    Yields
    ------
    distributed.Client
    """
    from distributed import Client
    with Client(address, timeout="30s") as client:
        yield client


def run_all(runs, client, out=print) -> list:
    """Run the given runs on the client's workers, in the given order, with a progress line per run.

    Parameters
    ----------
    runs : sequence of SweepRun
        Those to compute (the caller has left out the finished ones).
    client : distributed.Client
    out : callable, optional
        Takes each progress line.

    Returns
    -------
    list of dict
        :func:`run_one`'s result of every run, in the order they finished.
    """
    from distributed import as_completed
    start, results = time.time(), []
    futures = [client.submit(run_one, r, key=f"surfindent-{r.name}-{time.time_ns()}", priority=-k, pure=False)
               for k, r in enumerate(runs)]
    name_of = {f.key: r.name for f, r in zip(futures, runs)}
    counts = dict(ok=0, failed=0, skipped=0)
    for fut in as_completed(futures):
        try:
            res = fut.result()
        except Exception as e:                       # the worker itself failed (lost, cannot import …)
            res = dict(name=name_of[fut.key], status="failed", seconds=0.0, error=f"{type(e).__name__}: {e}",
                       worker=None)
        results.append(res)
        counts[res["status"]] += 1
        done = len(results)
        elapsed = time.time() - start
        left = elapsed / done * (len(runs) - done)
        what = dict(ok=f"ok in {res['seconds']:.0f} s", skipped="skipped (done or running elsewhere)",
                    failed=f"FAILED ({res['error']})")[res["status"]]
        where = f" on {res['worker']}" if (res["worker"] or "inproc").split("://")[0] in ("tcp", "tls") else ""
        out(f"[{done}/{len(runs)}] {res['name']}: {what}{where}; {counts['ok']} done, {counts['failed']} failed, "
            f"{len(runs) - done} left, about {left / 60:.1f} min left")
    failed = [r["name"] for r in results if r["status"] == "failed"]
    out(f"finished in {(time.time() - start) / 60:.1f} min: {counts['ok']} ran, {counts['skipped']} skipped, "
        f"{len(failed)} failed" + (f" ({', '.join(failed)})" if failed else ""))
    return results


def shell_line(run: SweepRun) -> str:
    """The run's command as one shell line (for a dry run).

    Parameters
    ----------
    run : SweepRun

    Returns
    -------
    str
    """
    return shlex.join(run.command(os.path.basename(sys.executable)))
