"""Compression runs on the 12 grids and the plane, as parallel YADE processes (resumable).

    python3 scripts/compression_sweep.py [--preset small|full] [--sand GB|AT] [--modes elastic,plastic,plane]
                                         [--jobs N] [--runs-dir DIR] [--dry-run]

Each run is one ``yade -n -x scripts/compression.py`` process writing
DIR/<sand>_<preset>_<grid>_<mode>.h5; complete files are skipped (see surfindent.batch).
Make the sample first (scripts/make_sample.py) so that parallel runs do not race to make it.
"""
import argparse
import inspect
import os
import sys

_HERE = os.path.dirname(os.path.abspath(inspect.getsourcefile(lambda: 0) or sys.argv[0]))
REPO = os.path.dirname(_HERE)
sys.path.insert(0, os.path.join(REPO, "src"))

from surfindent import batch  # noqa: E402
from surfindent.grid import PAPER_GRIDS  # noqa: E402


def jobs(preset, sand, modes, runs_dir, hardness=5.0):
    script = os.path.join(REPO, "scripts", "compression.py")
    out = []
    for mode in modes:
        grids = [None] if mode == "plane" else PAPER_GRIDS
        for g in grids:
            args = ["--preset", preset, "--sand", sand, "--mode", mode, "--quiet"]
            if g is None:
                name, cost = f"{sand}_{preset}_plane_plane", 1.0
            else:
                rs, ov = g[0] * 1e3, g[1]
                args += ["--rs", f"{rs!r}", "--ov", f"{ov!r}"]
                tag = f"H{hardness:g}" if mode == "plastic" else mode
                name, cost = f"{sand}_{preset}_rs{rs:g}_ov{ov:g}_{tag}", 1.0 + (ov / rs)**2 * 1e-3
            if mode == "plastic":
                args += ["--hardness", f"{hardness!r}"]
            out.append(batch.Job(name, script, args, os.path.join(runs_dir, name + ".h5"), cost))
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--preset", choices=("small", "full"), default="small")
    ap.add_argument("--sand", choices=("GB", "AT"), default="GB")
    ap.add_argument("--modes", default="elastic,plastic,plane", help="comma-separated: elastic, plastic, plane")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel YADE processes (default: cores)")
    ap.add_argument("--runs-dir", default=os.path.join(REPO, "out", "compression"), help="folder of the run files")
    ap.add_argument("--dry-run", action="store_true", help="list the runs to do, run nothing")
    args = ap.parse_args(argv)
    modes = [m for m in args.modes.split(",") if m]
    bad = [m for m in modes if m not in ("elastic", "plastic", "plane")]
    if bad or args.jobs < 1:
        ap.error(f"unknown modes {bad}" if bad else "--jobs must be >= 1")
    failed = batch.run_all(jobs(args.preset, args.sand, modes, args.runs_dir), args.jobs, dry_run=args.dry_run,
                           out=lambda line: print(line, flush=True))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
