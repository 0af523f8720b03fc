"""``scripts/bench_sweep.py``: eight short impact runs swept with one and with two dask workers.

The same eight runs (scripts/impact.py on the grid rs = 0.25 mm, ov = 2, V = 5 to 40 m/s, a few seconds each) are
swept twice through :mod:`surfindent.sweeps.dask_runner` on a local cluster, with one worker, then with
``--workers``, in fresh folders; the wall times include starting and stopping the cluster. The last line is (one
line)

    workers=<N> speedup=<T_1 / T_N> efficiency=<speedup / N> overhead_s_per_run=<(T_1 - sum of the runs) / 8> \
    idle_cpu_share=<the sweep process's CPU time / wall time while its workers wait on runs>

where a run's time is that of its YADE process (python3, import of YADE, the run, its file), so the overhead is
what the sweep adds: the cluster, the resume check, the lock, the log; the idle share (of one core) is what the sweep
process takes from hours-long runs, measured over :data:`IDLE_SECONDS` while each worker waits on a process that
sleeps. Targets: speedup >= 1.8 with two workers on two cores, overhead <= 1 s per run, idle share <= 0.02. Run it
on an otherwise idle machine: both sweeps share it with whatever else runs."""
import os
import tempfile
import time

from ..paths import REPO
from ..sweeps import dask_runner
from . import options

VELOCITIES = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0)        # [m/s]
IDLE_SECONDS = 20.0     # [s] the idle share's measuring time


def sweep_once(folder: str, workers: int) -> tuple:
    """Sweep the eight runs into ``folder``; returns (wall time [s], sum of the runs' process times [s]).
    Raises RuntimeError if a run did not run."""
    script = os.path.join(REPO, "scripts", "impact.py")
    runs = [dask_runner.SweepRun(f"V{v:g}", script, ["--rs", "0.25", "--ov", "2", "--velocity", f"{v:g}", "--quiet"],
                                 os.path.join(folder, f"V{v:g}.h5")) for v in VELOCITIES]
    start = time.time()
    with dask_runner.local_client(workers) as client:
        results = dask_runner.run_all(runs, client, out=lambda line: print("  " + line, flush=True))
    wall = time.time() - start
    failed = [r["name"] for r in results if r["status"] != "ok"]
    if failed:
        raise RuntimeError(f"runs {failed} did not run (see their logs in {folder})")
    return wall, sum(r["seconds"] for r in results)


def idle_cpu_share(folder: str, workers: int) -> float:
    """The sweep process's CPU time over :data:`IDLE_SECONDS` of wall time [fraction of one core] while each of its
    ``workers`` waits on a run process that sleeps (as a sweep of long runs spends its time)."""
    script = os.path.join(folder, "sleeper.py")
    with open(script, "w") as f:
        f.write(f"import time; time.sleep({IDLE_SECONDS + 10.0})\n")
    runs = [dask_runner.SweepRun(f"sleep{i}", script, [], os.path.join(folder, f"sleep{i}.h5")) for i in range(workers)]
    with dask_runner.local_client(workers) as client:
        futures = client.map(dask_runner.run_one, runs, pure=False)
        time.sleep(5.0)         # the cluster started, the processes running
        cpu, wall = time.process_time(), time.time()
        time.sleep(IDLE_SECONDS)
        share = (time.process_time() - cpu) / (time.time() - wall)
        client.gather(futures)
    return share


def main(argv: list) -> int:
    """Run the benchmark (the last line printed is the measures); returns the exit status."""
    ap = options.parser("Eight short impact runs swept with one and with N dask workers: speed-up, overhead.")
    ap.add_argument("--workers", type=options.int_at_least(2), default=2,
                    help="workers of the second sweep (default 2)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench_sweep-") as tmp:
        print(f"{len(VELOCITIES)} runs, 1 worker:", flush=True)
        t1, runs1 = sweep_once(os.path.join(tmp, "one"), 1)
        print(f"{len(VELOCITIES)} runs, {args.workers} workers:", flush=True)
        tn, _ = sweep_once(os.path.join(tmp, "many"), args.workers)
        print(f"the sweep process's CPU while {args.workers} runs go on ({IDLE_SECONDS:g} s):", flush=True)
        idle = idle_cpu_share(tmp, args.workers)
    speedup = t1 / tn
    print(f"1 worker: {t1:.1f} s (runs {runs1:.1f} s), {args.workers} workers: {tn:.1f} s")
    print(f"workers={args.workers} speedup={speedup:.3f} efficiency={speedup / args.workers:.3f} "
          f"overhead_s_per_run={(t1 - runs1) / len(VELOCITIES):.3f} idle_cpu_share={idle:.4f}")
    return 0
