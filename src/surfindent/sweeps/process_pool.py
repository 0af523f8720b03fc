"""Run many YADE scenario processes in parallel: resumable, lock-protected, with progress.

Each job is one ``python3 <script> <args> --threads <threads> --out <path> --force`` process
(YADE's scene is a singleton), started with this process's Python (Debian's, which the
scripts insist on), not through the ``yade`` launcher: no banner, no Python prompt or XMLRPC
server opened. ``--force`` because the pool owns its folder: only an incomplete or unreadable
file is ever replaced. A job whose output file exists and is complete (``is_complete``) is
skipped, so a killed batch resumes where it stopped; a job being computed is marked by a
lock file holding its process id, so several batch commands may share an output folder.
Each job's log is kept beside its output (``<path without .h5>.log``).
"""
import concurrent.futures
import os
import subprocess
import sys
import time
from dataclasses import dataclass

from ..io.hdf5 import is_complete


@dataclass
class Job:
    """One run of a sweep.

    Attributes
    ----------
    name : str
        For progress lines.
    script : str
        Path of the scenario script.
    args : list of str
        Its arguments, without --out.
    path : str
        Output file.
    cost : float
        Relative cost estimate (scheduling, time left).
    threads : int
        YADE's threads in the job (``--threads``).
    """
    name: str
    script: str
    args: list
    path: str
    cost: float = 1.0
    threads: int = 1


def claim(path: str) -> str:
    """Take the job writing ``path`` unless it is complete or another live process runs it.

    Parameters
    ----------
    path : str
        The job's output file; its lock file is beside it (``.lock``, holding a PID).

    Returns
    -------
    str or None
        The lock path, or None to skip the job.
    """
    lock = path[:-3] + ".lock"
    if is_complete(path):
        return None
    try:
        with open(lock) as f:
            os.kill(int(f.read().strip()), 0)
        return None                      # a live process holds it
    except (OSError, ValueError):
        pass                             # no lock, or a stale one from a killed batch
    with open(lock, "w") as f:
        f.write(str(os.getpid()))
    return lock


def run_job(job: Job) -> tuple:
    """Run one job.

    Parameters
    ----------
    job : Job

    Returns
    -------
    tuple
        ``(job, seconds, error text or None, skipped)``.
    """
    lock = claim(job.path)
    if lock is None:
        return job, 0.0, None, True
    try:
        start = time.time()
        log = job.path[:-3] + ".log"
        cmd = [sys.executable, job.script, *job.args, "--threads", str(job.threads), "--out", job.path, "--force"]
        with open(log, "w") as f:
            rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL).returncode
        ok = rc == 0 and is_complete(job.path)
        return job, time.time() - start, None if ok else f"exit code {rc}, see {log}", False
    finally:
        os.remove(lock)


def run_all(jobs, n_parallel: int, longest_first: bool = True, dry_run: bool = False, out=print) -> list:
    """Run the incomplete jobs, several at a time, with progress and the time left.

    Parameters
    ----------
    jobs : sequence of Job
    n_parallel : int
        Processes at a time.
    longest_first : bool, optional
        Order by decreasing cost.
    dry_run : bool, optional
        Only list the jobs to do.
    out : callable, optional
        Takes each progress line.

    Returns
    -------
    list of str
        Names of the failed jobs.
    """
    todo = [j for j in jobs if not is_complete(j.path)]
    todo.sort(key=lambda j: -j.cost if longest_first else j.cost)
    out(f"{len(jobs) - len(todo)} runs already complete, {len(todo)} to do, {n_parallel} at a time")
    if dry_run:
        for j in todo:
            out(f"  {j.path}: {os.path.basename(j.script)} {' '.join(j.args)}")
        return []
    for j in todo:
        os.makedirs(os.path.dirname(os.path.abspath(j.path)), exist_ok=True)
    failed, start, cost_left, cost_done = [], time.time(), sum(j.cost for j in todo), 0.0
    with concurrent.futures.ThreadPoolExecutor(max_workers=n_parallel) as pool:
        futures = [pool.submit(run_job, j) for j in todo]
        for k, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            job, seconds, error, skipped = fut.result()
            cost_done += job.cost
            elapsed = time.time() - start
            eta = elapsed * (cost_left / cost_done - 1) if cost_done else float("nan")
            status = "skipped (done or running elsewhere)" if skipped else \
                "ok" if error is None else f"FAILED ({error})"
            out(f"[{k}/{len(todo)}] {job.name}: {seconds:.0f} s {status}; "
                f"elapsed {elapsed / 60:.1f} min, about {eta / 60:.1f} min left")
            if error:
                failed.append(job.name)
    out(f"finished in {(time.time() - start) / 60:.1f} min; {len(failed)} failed"
        + (f": {', '.join(failed)}" if failed else ""))
    return failed
