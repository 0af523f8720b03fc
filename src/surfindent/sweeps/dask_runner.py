"""Run a sweep's scenario processes on dask.distributed: locally or through a running scheduler.

Each run is its own YADE process, ``<Debian's python3> scripts/<scenario>.py <args> --out <DIR/name.h5> --force``
(YADE's scene is a singleton; started from python3, not the ``yade`` launcher, so the run opens no port). dask places
the runs on its workers; this module adds what dask does not give. **Resume**: a run whose file is complete and was made
with the same arguments (:data:`IGNORED` aside: they change a result by round-off at most) is skipped
(:func:`resume_state`); one made with other arguments is a conflict, redone only with ``--force``, also when another
sweep made it after this one looked (:func:`run_one` looks again under the run's lock); so is one whose row asks for the
final state (``--final-state``) its folder lacks: only a new run writes it. **Atomic results**: the
scenarios write their file under a temporary name and rename it when complete, so a killed run leaves no file that looks
finished. **Locks**: a run being computed is marked by ``<name>.lock``, taken atomically and held by the run process
itself for its whole life (:mod:`surfindent.sweeps.locks`), so two sweeps sharing a folder do not compute a run twice,
and a dead process's lock is taken over; the run process dies with the sweep or worker that started it. **Failures**:
reported with the end of the run's log (``<name>.log``, beside its file); the others go on. **Progress**: a line per
finished run (done, failed, left, time left). **Faults**: a lost scheduler or a full output folder stops the sweep with
one line (:class:`~surfindent.errors.UserError`); at the end :func:`incomplete` names every run without a complete file
of its own arguments, with its lock or what differs. **Files, not links**: a run's log is opened only as a regular file
(:func:`surfindent.io.atomic.open_file`), never through a link or a FIFO.

The local cluster (:func:`local_client`) runs scheduler and workers as threads of this process, talking through memory
(dask's ``inproc``), its status pages bound to 127.0.0.1. With an address (:func:`remote_client`) the runs go to a
``dask scheduler`` whose workers may be on other machines: they need this repository and the output folder at the same
paths (a shared folder) and ``src/`` on their PYTHONPATH; over TLS, scheduler, nannies and workers load
:mod:`surfindent.sweeps.tls` (its connections would drop at random on Debian 13), which the sweep checks."""
import contextlib
import logging
import os
import shlex
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Iterator, Optional

from ..errors import UserError
from ..io import atomic, checkpoint_files
from ..io.hdf5 import command_line, is_complete
from ..paths import REPO
from . import locks

if TYPE_CHECKING:   # for annotations only: dask is imported inside the functions that use it
    import distributed

# do not change what a run computes (--plot: a figure of it), beyond the round-off that the thread count brings
# in; --checkpoint-every is not among them: the steps a run is read back at change its numbers far beyond
# round-off in a granular run (surfindent.dem.checkpoint), so another interval is another run
IGNORED = {"--out": 1, "--force": 0, "--threads": 1, "--quiet": 0, "--checkpoint-dir": 1, "--keep-checkpoint": 0,
           "--final-state": 0, "--plot": 1}
LOG_TAIL = 3                                                          # lines of a failed run's log shown


@dataclass
class SweepRun:
    """One scenario process of a sweep."""
    name: str
    script: str     # path of scripts/<scenario>.py
    args: list      # its arguments (a subcommand first if it has one), without --out
    path: str       # the HDF5 file it writes; its log and lock are beside it

    @property
    def log(self) -> str:
        """The run's log file (its standard output and error)."""
        return self.path[:-3] + ".log"

    @property
    def lock(self) -> str:
        """The run's lock file (:func:`surfindent.sweeps.locks.lock_path`)."""
        return locks.lock_path(self.path)

    @property
    def final_state(self) -> Optional[str]:
        """The folder of the final state the run's row asks for (``--final-state``:
        :func:`surfindent.io.checkpoint_files.final_state_folder`), or None."""
        return checkpoint_files.final_state_folder(self.path) if "--final-state" in self.args else None

    @property
    def files(self) -> tuple:
        """The files the sweep writes for the run: its HDF5 file, log and lock."""
        return self.path, self.log, self.lock

    def command(self, python: str = sys.executable) -> list:
        """The run's command line; ``python``: the interpreter (default this one: Debian's, which the scripts insist
        on)."""
        return [python, self.script, *self.args, "--out", self.path, "--force"]


def option_map(args: list) -> dict:
    """Command-line arguments as ``{option: values}``, without :data:`IGNORED` (``--out``, ``--force``, ``--threads``,
    ``--quiet``, the checkpoint folder options...); leading words (a subcommand) under ``""``."""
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


CONFLICT = "conflict: "      # how resume_state's verdict on a file made with other arguments starts
NO_FINAL_STATE = "no final state: "      # ... on one of the same arguments without the final state its row asks for


def resume_state(run: SweepRun) -> str:
    """What to do with a run, judged from its file: ``"todo"`` (no complete file), ``"done"`` (complete, same
    arguments), ``"conflict: <what differs>"`` (complete, made with other arguments) or ``"no final state: <its
    folder>"`` (complete, same arguments, but the final state its row asks for is not there:
    :attr:`SweepRun.final_state`)."""
    if not is_complete(run.path):
        return "todo"
    stored = command_line(run.path)
    old, new = option_map(stored[1:] if stored else []), option_map(run.args)
    if old == new:
        if run.final_state and checkpoint_files.saved_step(run.final_state) is None:
            return NO_FINAL_STATE + run.final_state
        return "done"
    diff = sorted(set(old.items()) ^ set(new.items()))
    keys = sorted({k for k, _ in diff})
    return CONFLICT + ", ".join(f"{k or 'subcommand'} {' '.join(old.get(k, ('(absent)',)))} in the file, "
                                f"{' '.join(new.get(k, ('(absent)',)))} in the table" for k in keys)


def not_the_rows(state: str) -> str:
    """Why a complete file is not its row's, in words, from a :func:`resume_state` verdict other than ``"todo"`` and
    ``"done"``: ``"a complete file made with other arguments: <what differs>"`` or ``"a complete file without the final
    state <folder> its row asks for: the run must be redone"``."""
    if state.startswith(NO_FINAL_STATE):
        return (f"a complete file without the final state {state[len(NO_FINAL_STATE):]} its row asks for: the run must "
                "be redone")
    return f"a complete file made with other arguments: {state[len(CONFLICT):]}"


# the run process dies with the thread that started it (PR_SET_PDEATHSIG = 1: SIGTERM, which the
# scenarios take as Ctrl-C), so a killed sweep or dask worker takes its runs along; set by the
# child itself before it becomes the run (preexec_fn is unsafe in a threaded process), and
# the child gives up if that thread had already gone
_DIE_WITH_PARENT = ("import ctypes, os, signal, sys; ctypes.CDLL(None).prctl(1, signal.SIGTERM); "
                    "os.getppid() == int(sys.argv[1]) or os._exit(1); os.execv(sys.argv[2], sys.argv[2:])")


def _settled(run, force):
    """What a run needs no process for, as :func:`run_one`'s result entries: its file is done (``"skipped"``), or is
    not its row's (:func:`not_the_rows`) and ``force`` is not given (``"conflict"``, saying why); None: run it."""
    state = resume_state(run)
    if state == "done":
        return dict(status="skipped")
    if state != "todo" and not force:
        return dict(status="conflict", error=f"{run.path} is {not_the_rows(state)}; --force redoes it")
    return None


def _no_space(error, folder):
    """The message of a full disk, or None."""
    return f"no space left on device in {folder}" if atomic.no_space(error) else None


_RUNNING = set()        # the run processes this process started that still run (a local cluster's workers)


def _process(run, lock):
    """Run the scenario process, its log beside its file, holding the lock; its exit status."""
    with os.fdopen(atomic.open_file(run.log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC), "w") as log:
        proc = subprocess.Popen([sys.executable, "-c", _DIE_WITH_PARENT, str(os.getpid()), *run.command()],
                                stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, pass_fds=(lock.fd,))
    _RUNNING.add(proc)
    try:
        lock.note_run(proc.pid)
        while True:
            try:
                return proc.wait(timeout=locks.HEARTBEAT)
            except subprocess.TimeoutExpired:
                lock.heartbeat()
    finally:
        _RUNNING.discard(proc)


def stop_runs() -> None:
    """SIGTERM to the run processes this process started (the local cluster's): they stop as after ``kill PID``, their
    checkpoints kept, and the sweep's threads end without waiting for them."""
    for proc in list(_RUNNING):
        with contextlib.suppress(ProcessLookupError):
            proc.terminate()


def run_one(run: SweepRun, break_locks: bool = False, force: bool = False) -> dict:
    """Run one scenario process (what a dask worker executes); ``break_locks``: take other hosts' locks even when their
    heartbeat is recent; ``force``: replace a complete file made with other arguments.

    The run's lock (:mod:`surfindent.sweeps.locks`) is taken first and handed to the run process, which holds it as long
    as it lives; a run finished by another sweep meanwhile is not run again, nor replaced when that sweep made it with
    other arguments (unless ``force``). Returns ``name``, ``status`` (``"ok"``, ``"skipped"``: done, ``"busy"``: being
    computed by a live process, ``"conflict"``: a complete file of other arguments is there, or ``"failed"``),
    ``seconds`` (the process's wall time [s]), ``error`` (exit status and the end of the log, the lock's holder, what
    differs, or None), ``disk_full`` (the folder is full: the sweep stops), ``worker`` (the dask worker's address, None
    outside dask)."""
    result = dict(name=run.name, status="skipped", seconds=0.0, error=None, disk_full=False,
                  worker=_worker_address())
    settled = _settled(run, force)
    if settled:
        return dict(result, **settled)
    folder = os.path.dirname(run.path)
    try:
        os.makedirs(folder, exist_ok=True)
        lock = locks.claim(run.lock, break_locks)
    except OSError as e:
        full = _no_space(e, folder)
        return dict(result, status="failed", disk_full=full is not None, error=full or _in_words(e, run.lock))
    if lock is None:
        return dict(result, status="busy", error=locks.describe(run.lock))
    try:
        settled = _settled(run, force)        # finished by another sweep between the look and the claim
        if settled:
            return dict(result, **settled)
        start = time.time()
        rc = _process(run, lock)
        result["seconds"] = time.time() - start
        if rc == 0 and is_complete(run.path):
            result["status"] = "ok"
        else:
            with open(run.log, errors="replace") as f:
                tail = [line.rstrip() for line in f.readlines()[-LOG_TAIL:]]
            full = _no_space(" ".join(tail), folder)
            result.update(status="failed", disk_full=full is not None, error=(f"{full}; " if full else "")
                          + f"exit status {rc}; {run.log} ends: " + " | ".join(tail))
    except OSError as e:
        full = _no_space(e, folder)
        result.update(status="failed", disk_full=full is not None, error=full or _in_words(e))
    finally:
        lock.release()
    return result


def _in_words(error, lock=None):
    """An OSError of a run in one line: a :class:`~surfindent.io.atomic.NotAFile`'s own, else its type and text (after
    ``"cannot take the lock LOCK"`` when it came from claiming ``lock``)."""
    if isinstance(error, atomic.NotAFile):
        return str(error)
    return f"cannot take the lock {lock}: {error}" if lock else f"{type(error).__name__}: {error}"


def incomplete(runs: list) -> list:
    """The runs without a complete file of their own row (its arguments, its final state), for the sweep's last word:
    each ``"<name> (<lock described>)"``, or ``"<name> (<why the file is not its row's>)"`` (:func:`not_the_rows`)."""
    left = []
    for r in runs:
        state = resume_state(r)
        if state == "todo":
            left.append(f"{r.name} ({locks.describe(r.lock)})")
        elif state != "done":
            left.append(f"{r.name} ({not_the_rows(state)})")
    return left


def _worker_address():
    from distributed import get_worker
    try:
        return get_worker().address
    except ValueError:                   # not in a dask worker
        return None


# dask's periodic work that a sweep of runs lasting minutes to hours does not need, slowed down in the local cluster:
# the workers' stack sampling (every 10 ms), work stealing (every 100 ms), the event loop's tick (20 ms) and the memory
# monitor (100 ms). With dask's defaults the sweep process took 5.3 % of a core while its two workers waited on their
# runs, 0.8 % with these (distributed 2022.12 on Debian 12; CPU taken from the runs; scripts/bench_sweep.py measures
# it).
QUIET_LOCAL_CLUSTER = {"distributed.worker.profile.interval": "1s", "distributed.worker.profile.cycle": "10s",
                       "distributed.scheduler.work-stealing": False, "distributed.admin.tick.interval": "1s",
                       "distributed.worker.memory.monitor-interval": "1s"}


@contextlib.contextmanager
def local_client(jobs: int) -> Iterator:
    """A dask client of a cluster inside this process: ``jobs`` workers (runs at a time) of one thread each, its
    status pages on 127.0.0.1 (dask's HTTP servers cannot be switched off: without an address they listen on every
    interface, 8787 first), dask's periodic bookkeeping slowed (:data:`QUIET_LOCAL_CLUSTER`).

    Once the cluster is closed, asyncio's log is off in this process: on a busy machine dask's closing of its
    in-process comms times out inside futures nobody reads, and asyncio printed "Future exception was never
    retrieved ... TimeoutError" when they were collected, after the sweep's last line (seen with two sweeps on
    two busy cores; the runs' files were right)."""
    import dask
    from distributed import Client, LocalCluster
    try:
        with dask.config.set(QUIET_LOCAL_CLUSTER), \
                LocalCluster(n_workers=jobs, threads_per_worker=1, processes=False, dashboard_address="127.0.0.1:0",
                             worker_dashboard_address="127.0.0.1:0") as cluster, Client(cluster) as client:
            yield client
    finally:
        logging.getLogger("asyncio").setLevel(logging.CRITICAL)


TLS_SETTINGS = ("ca-file", "client.cert", "client.key")      # under distributed.comm.tls in dask's configuration


def missing_tls_settings(address: str) -> list:
    """The TLS settings a ``tls://`` address needs that dask's configuration lacks, as environment variables
    (``DASK_DISTRIBUTED__COMM__TLS__CA_FILE``, …); empty for another protocol or when all are set."""
    if not address.startswith("tls://"):
        return []
    import dask
    import distributed  # noqa: F401  (loads distributed's configuration)
    return ["DASK_DISTRIBUTED__COMM__TLS__" + s.replace(".", "__").replace("-", "_").upper()
            for s in TLS_SETTINGS if not dask.config.get(f"distributed.comm.tls.{s}", None)]


@contextlib.contextmanager
def remote_client(address: str, timeout: float = 30.0) -> Iterator:
    """A dask client of a running scheduler (``tcp://host:8786``; ``tls://…`` with dask's TLS settings), tried for
    ``timeout`` [s]; UserError when it cannot be reached in time."""
    from distributed import Client
    from . import tls       # this process's TLS connections, before the first one
    # dask logs the broken connection of a lost scheduler with tracebacks, before the futures
    # fail and until the process ends: the sweep says it in one line instead (run_all)
    _quiet_dask()
    try:
        client = Client(address, timeout=f"{timeout}s")
    except OSError as e:
        raise UserError(f"cannot reach the scheduler at {address} ({e}): start it and its workers (README, Sweeps), "
                        "or give its address") from None
    with client:
        if address.startswith("tls://"):
            _check_tls(client, tls.missing(client))
        yield client


def _check_tls(client, missing):
    """UserError, one line saying what to do, when processes of a TLS cluster (``missing``: :func:`surfindent.sweeps.
    tls.missing`) run without :mod:`surfindent.sweeps.tls`: their connections drop at random on Debian 13."""
    if missing:
        raise UserError(f"{', '.join(missing)} of {client.scheduler.address} {'runs' if len(missing) == 1 else 'run'} "
                        "without surfindent.sweeps.tls, and with TLS on Debian 13 its connections drop at random "
                        "(workers lost): restart as in the README (On a cluster), with "
                        "--preload surfindent.sweeps.tls (the workers also --preload-nanny surfindent.sweeps.tls), "
                        "then run the same command")


class SchedulerLost(UserError):
    """The client lost its dask scheduler."""


def _scheduler_lost(client, error):
    """Whether a future's error means that the client lost its scheduler (dask cancels every future then)."""
    from concurrent.futures import CancelledError
    return isinstance(error, CancelledError) or client.status not in ("running", "newly-created")


def _quiet_dask() -> None:
    """dask's log messages off in this process: through its own loggers (dask's configuration gives some their own
    level) and through loggers without a handler (Python's last resort prints those). For a lost scheduler, and for a
    sweep that stops: its workers closed under their running tasks log the cancelled tasks (dask 2024 on Debian 13:
    "Async instruction ... ended with CancelledError", a WARNING after the sweep's one line)."""
    for name in [n for n in logging.root.manager.loggerDict if n.split(".")[0] == "distributed"] + ["distributed"]:
        logging.getLogger(name).setLevel(logging.CRITICAL)
    logging.getLogger().addHandler(logging.NullHandler())


def _ignore_further_stops() -> None:
    """Ctrl-C and SIGTERM do nothing from now on in this process: it is stopping already, its runs have had their
    SIGTERM, and a second signal (Ctrl-C twice, kill and kill again) landed inside dask's closing of the workers, which
    printed a CancelledError traceback after the sweep's one line. A handler that does nothing, not SIG_IGN: a run
    started in the meantime would inherit an ignored SIGTERM and outlive the sweep; a caught signal is reset by exec.
    SIGKILL still ends the sweep at once."""
    if threading.current_thread() is threading.main_thread():
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, _stopping_already)


def _stopping_already(signum, frame):
    """The signal handler of a sweep that is stopping: nothing more to do."""


def run_all(runs: list, client: "distributed.Client", out: Callable[[str], object] = print,
            break_locks: bool = False, force: bool = False) -> list:
    """Run ``runs`` (the caller has left out the finished ones) on the client's workers in their order, with a progress
    line per run to ``out``; ``break_locks`` and ``force`` as :func:`run_one`. Returns :func:`run_one`'s results in the
    order the runs finished.

    Raises UserError, one line saying what to do, when the client lost the scheduler (the runs still going are not
    counted as failed) or the output folder is full (the other runs are cancelled)."""
    from distributed import as_completed
    start, results = time.time(), []
    futures = [client.submit(run_one, r, break_locks, force, key=f"surfindent-{r.name}-{time.time_ns()}", priority=-k,
                             pure=False) for k, r in enumerate(runs)]
    name_of = {f.key: r.name for f, r in zip(futures, runs)}
    counts = dict(ok=0, failed=0, skipped=0, busy=0, conflict=0)
    try:
        for fut in as_completed(futures):
            res = _result(fut, client, name_of[fut.key])
            if res["disk_full"]:
                raise UserError(f"{res['error'].split(';')[0]}: {res['name']} was not written, "
                                f"{len(runs) - len(results) - 1} other runs not started or stopped; free space "
                                "(or give another --out) and run the same command (finished runs are kept)")
            results.append(res)
            counts[res["status"]] += 1
            done = len(results)
            left = (time.time() - start) / done * (len(runs) - done)
            what = dict(ok=f"ok in {res['seconds']:.0f} s", skipped="skipped (finished meanwhile by another sweep)",
                        busy=f"being computed elsewhere ({res['error']})", conflict=f"NOT RUN ({res['error']})",
                        failed=f"FAILED ({res['error']})")[res["status"]]
            where = f" on {res['worker']}" if (res["worker"] or "inproc").split("://")[0] in ("tcp", "tls") else ""
            out(f"[{done}/{len(runs)}] {res['name']}: {what}{where}; {counts['ok']} done, {counts['failed']} failed, "
                f"{len(runs) - done} left, about {left / 60:.1f} min left")
    except (KeyboardInterrupt, UserError) as e:
        # Ctrl-C, SIGTERM, a full disk, a lost scheduler: the runs still going on this machine's
        # workers stop now (resumable) rather than hold the sweep until they end
        _ignore_further_stops()
        _quiet_dask()
        if not isinstance(e, SchedulerLost):         # a lost scheduler cannot be asked (it times out)
            client.cancel(futures)
        stop_runs()
        raise
    failed = [r["name"] for r in results if r["status"] == "failed"]
    out(f"finished in {(time.time() - start) / 60:.1f} min: {counts['ok']} ran, {counts['skipped']} skipped, "
        f"{len(failed)} failed" + (f" ({', '.join(failed)})" if failed else "")
        + (f", {counts['busy']} being computed elsewhere" if counts["busy"] else "")
        + (f", {counts['conflict']} not run (made meanwhile, not as their rows ask)" if counts["conflict"] else ""))
    return results


def _result(fut, client, name):
    """A future's result; a failed worker (killed too often, cannot import ...) as a failed run; a lost scheduler as the
    UserError that says what to do."""
    try:
        return fut.result()
    except Exception as e:
        if _scheduler_lost(client, e):
            raise SchedulerLost(f"lost the scheduler at {client.scheduler.address}; restart it and the workers, "
                                "then run the same command (finished runs are kept)") from None
        if "deserialization of the task graph" in str(e):     # dask >= 2024: the scheduler unpickles the tasks
            src = os.path.join(REPO, "src")
            raise UserError(f"the scheduler at {client.scheduler.address} cannot read the sweep's tasks: start it "
                            f"with this checkout's src on its path (PYTHONPATH={src}, as the workers; README, On a "
                            "cluster), then run the same command") from None
        return dict(name=name, status="failed", seconds=0.0, error=f"{type(e).__name__}: {e}", disk_full=False,
                    worker=None)


def shell_line(run: SweepRun) -> str:
    """The run's command as one shell line (for a dry run)."""
    return shlex.join(run.command(os.path.basename(sys.executable)))
