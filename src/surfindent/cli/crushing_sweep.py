"""``scripts/crushing_sweep.py``: the crushing runs of the paper's Sec. 5 as parallel YADE processes (resumable).

GB and AT grains, rigid plates and indentable ones at H = 2.5 and 6 GPa, wet; a dry GB run;
the GB run at 2.5 GPa with the load +-20 % and at half the approach speed
(:data:`surfindent.sweeps.paper_sweeps.CRUSHING_RUNS`). Each run is one
``scripts/crushing.py`` process (:mod:`surfindent.sweeps.process_pool`) writing
DIR/<run>.h5; complete files are skipped,
and a killed run resumes from its checkpoint.
"""
import os

from ..paths import OUT
from ..sweeps import paper_sweeps, process_pool
from . import options


def main(argv: list) -> int:
    """Run the incomplete crushing runs.

    Parameters
    ----------
    argv : list of str

    Returns
    -------
    int
        1 if a run failed, else 0.
    """
    ap = options.parser("The crushing runs of the paper's Sec. 5 as parallel YADE processes (resumable).")
    ap.add_argument("--preset", choices=("full", "small"), default="full", help="crushing preset (default full)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel YADE processes (default: cores)")
    ap.add_argument("--runs-dir", default=os.path.join(OUT, "crushing"), help="folder of the run files "
                                                                              "(default out/crushing)")
    ap.add_argument("--only", nargs="+", default=None,
                    help="run only these runs (names, e.g. GB_full_H2.5_wet; default all)")
    options.add_quantity(ap, "density-scaling", 1.0)
    ap.add_argument("--dry-run", action="store_true", help="list the runs to do, run nothing")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        ap.error("--jobs must be >= 1")
    jobs = paper_sweeps.crushing_jobs(args.preset, args.runs_dir, density_scaling=args.density_scaling)
    if args.only:
        unknown = set(args.only) - {j.name for j in jobs}
        if unknown:
            ap.error(f"unknown runs {sorted(unknown)}; known: {', '.join(j.name for j in jobs)}")
        jobs = [j for j in jobs if j.name in args.only]
    failed = process_pool.run_all(jobs, args.jobs, longest_first=False, dry_run=args.dry_run,
                                  out=lambda line: print(line, flush=True))
    return 1 if failed else 0
