"""``scripts/compression_sweep.py``: compression runs on the 12 grids and the plane, as parallel YADE processes.

Each run is one ``scripts/compression.py`` process writing
DIR/<sand>_<preset>_<grid>_<mode>.h5; complete files are skipped
(:mod:`surfindent.sweeps.process_pool`). Make the sample first (scripts/make_sample.py) so
that parallel runs do not race to make it.
"""
import os

from ..models.grid import CONVENTIONS
from ..paths import OUT
from ..sweeps import paper_sweeps, process_pool
from . import options


def main(argv: list) -> int:
    """Run the sweep's incomplete runs.

    Parameters
    ----------
    argv : list of str

    Returns
    -------
    int
        1 if a run failed, else 0.
    """
    ap = options.parser("Compression runs on the 12 grids and the plane, as parallel YADE processes (resumable).")
    ap.add_argument("--preset", choices=("small", "full"), default="small", help="sample size (default small)")
    ap.add_argument("--sand", choices=("GB", "AT"), default="GB", help="sand type (default GB)")
    ap.add_argument("--modes", default=",".join(paper_sweeps.COMPRESSION_MODES),
                    help="comma-separated: elastic, plastic, plane (default all three)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel YADE processes (default: cores)")
    ap.add_argument("--runs-dir", default=os.path.join(OUT, "compression"),
                    help="folder of the run files (default out/compression)")
    ap.add_argument("--grids", choices=tuple(paper_sweeps.GRID_SETS), default="all",
                    help="all 12 grids (default), or a subset (coarsest: rs = 0.25 mm; chosen: rs = 0.15 mm, ov = 2)")
    ap.add_argument("--grid-convention", choices=CONVENTIONS, default="tiling", help="of every run (default tiling)")
    ap.add_argument("--dry-run", action="store_true", help="list the runs to do, run nothing")
    args = ap.parse_args(argv)
    modes = [m for m in args.modes.split(",") if m]
    bad = [m for m in modes if m not in paper_sweeps.COMPRESSION_MODES]
    if bad or args.jobs < 1:
        ap.error(f"unknown modes {bad}" if bad else "--jobs must be >= 1")
    jobs = paper_sweeps.compression_jobs(args.preset, args.sand, modes, args.runs_dir,
                                         grids=paper_sweeps.GRID_SETS[args.grids],
                                         extra_args=["--grid-convention", args.grid_convention])
    failed = process_pool.run_all(jobs, args.jobs, dry_run=args.dry_run, out=lambda line: print(line, flush=True))
    return 1 if failed else 0
