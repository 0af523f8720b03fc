"""Run an impact sweep (the paper's Figs. 5, 6a, 6b) as parallel YADE processes.

    python3 scripts/impact_sweep.py fig5|fig6a|fig6b|all [--jobs N] [--runs-dir DIR]
                                    [--grids all|coarse|medium|finest] [--order longest|shortest]
                                    [--dry-run]

Each run is its own ``yade -n -x scripts/impact.py`` process (YADE's scene is a
singleton), writing ``DIR/<sweep>/<run>.h5``. Runs whose file exists and is complete are
skipped, so a killed sweep resumes where it stopped; an interrupted run leaves no file (the
HDF5 writer renames a finished file into place). Several sweep commands may share a folder:
a run being computed is marked by a lock file holding its process id. Progress, with an estimate of the time
left, is printed after each run; each run's log is kept beside its file. The sweeps are
defined in ``surfindent.impact_sweeps``. Use the same YADE_PREFIX as for single runs.
"""
import argparse
import concurrent.futures
import inspect
import os
import subprocess
import sys
import time

_HERE = os.path.dirname(os.path.abspath(inspect.getsourcefile(lambda: 0) or sys.argv[0]))
REPO = os.path.dirname(_HERE)
sys.path.insert(0, os.path.join(REPO, "src"))

from surfindent import h5out, impact_sweeps  # noqa: E402
from surfindent.grid import PAPER_GRIDS  # noqa: E402

GRID_SETS = {"all": PAPER_GRIDS,
             "coarse": tuple(g for g in PAPER_GRIDS if g[0] >= 0.15e-3),   # quick look
             "medium": tuple(g for g in PAPER_GRIDS if g[0] >= 0.10e-3),
             "finest": tuple(g for g in PAPER_GRIDS if g[0] < 0.10e-3)}    # rs = 0.05 mm: hours


def claim(path):
    """Take the run at ``path`` unless it is complete or another live process runs it (its
    lock file names a live PID). Returns the lock path, or None to skip the run."""
    lock = path[:-3] + ".lock"
    if h5out.is_complete(path):
        return None
    try:
        with open(lock) as f:
            os.kill(int(f.read().strip()), 0)
        return None                      # a live process holds it
    except (OSError, ValueError):
        pass                             # no lock, or a stale one from a killed sweep
    with open(lock, "w") as f:
        f.write(str(os.getpid()))
    return lock


def run_one(run, path):
    """Run one impact process; return (run, seconds, error text or None, skipped)."""
    lock = claim(path)
    if lock is None:
        return run, 0.0, None, True
    try:
        return (*run_process(run, path), False)
    finally:
        os.remove(lock)


def run_process(run, path):
    start = time.time()
    log = path[:-3] + ".log"
    cmd = ["yade", "-n", "-x", os.path.join(REPO, "scripts", "impact.py"), *run.args(), "--out", path, "--quiet"]
    with open(log, "w") as f:
        rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL).returncode
    ok = rc == 0 and h5out.is_complete(path)
    return run, time.time() - start, None if ok else f"exit code {rc}, see {log}"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep", choices=impact_sweeps.SWEEPS + ("all",))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel YADE processes (default: cores)")
    ap.add_argument("--runs-dir", default=os.path.join(REPO, "out", "impact"), help="folder of the run files")
    ap.add_argument("--grids", choices=tuple(GRID_SETS), default="all",
                    help="all 12 grids (default); coarse: rs >= 0.15 mm; medium: rs >= 0.10 mm; "
                         "finest: rs = 0.05 mm only (disjoint sets can run as separate commands)")
    ap.add_argument("--order", choices=("longest", "shortest"), default="longest",
                    help="run the longest runs first (best use of the workers, default) or the shortest")
    ap.add_argument("--dry-run", action="store_true", help="list the runs to do, run nothing")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        ap.error("--jobs must be >= 1")
    grids = GRID_SETS[args.grids]
    sweeps = impact_sweeps.SWEEPS if args.sweep == "all" else (args.sweep,)
    todo, done = [], 0
    for sweep in sweeps:
        os.makedirs(os.path.join(args.runs_dir, sweep), exist_ok=True)
        for run in impact_sweeps.runs(sweep, grids):
            path = os.path.join(args.runs_dir, sweep, run.name + ".h5")
            if h5out.is_complete(path):
                done += 1
            else:
                todo.append((run, path))
    todo.sort(key=lambda rp: -rp[0].cost() if args.order == "longest" else rp[0].cost())
    print(f"{done} runs already complete, {len(todo)} to do, {args.jobs} at a time", flush=True)
    if args.dry_run:
        for run, path in todo:
            print(f"  {path}: impact.py {' '.join(run.args())}")
        return 0
    failed, start, cost_left, cost_done = [], time.time(), sum(r.cost() for r, _ in todo), 0.0
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_one, run, path) for run, path in todo]
        for k, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            run, seconds, error, skipped = fut.result()
            cost_done += run.cost()
            elapsed = time.time() - start
            eta = elapsed * (cost_left / cost_done - 1) if cost_done else float("nan")
            status = "skipped (done or running elsewhere)" if skipped else "ok" if error is None else f"FAILED ({error})"
            print(f"[{k}/{len(todo)}] {run.sweep}/{run.name}: {seconds:.0f} s {status}; "
                  f"elapsed {elapsed / 60:.1f} min, about {eta / 60:.1f} min left", flush=True)
            if error:
                failed.append(run.name)
    print(f"sweep finished in {(time.time() - start) / 60:.1f} min; {len(failed)} failed"
          + (f": {', '.join(failed)}" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
