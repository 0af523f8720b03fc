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
import inspect
import os
import sys

_HERE = os.path.dirname(os.path.abspath(inspect.getsourcefile(lambda: 0) or sys.argv[0]))
REPO = os.path.dirname(_HERE)
sys.path.insert(0, os.path.join(REPO, "src"))

from surfindent import batch, impact_sweeps  # noqa: E402
from surfindent.grid import PAPER_GRIDS  # noqa: E402

GRID_SETS = {"all": PAPER_GRIDS,
             "coarse": tuple(g for g in PAPER_GRIDS if g[0] >= 0.15e-3),   # quick look
             "medium": tuple(g for g in PAPER_GRIDS if g[0] >= 0.10e-3),
             "finest": tuple(g for g in PAPER_GRIDS if g[0] < 0.10e-3)}    # rs = 0.05 mm: hours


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
    script = os.path.join(REPO, "scripts", "impact.py")
    jobs = [batch.Job(f"{sweep}/{run.name}", script, run.args() + ["--quiet"],
                      os.path.join(args.runs_dir, sweep, run.name + ".h5"), run.cost())
            for sweep in sweeps for run in impact_sweeps.runs(sweep, grids)]
    failed = batch.run_all(jobs, args.jobs, longest_first=args.order == "longest", dry_run=args.dry_run,
                           out=lambda line: print(line, flush=True))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
