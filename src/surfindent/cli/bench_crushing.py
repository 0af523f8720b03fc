"""``scripts/bench_crushing.py``: the speed of a full crushing run and the share of the breakage check.

Runs the full preset (GB, indentable plates H = 2.5 GPa, wet) for --seconds of wall time
from the start, with YADE's engine timers on, and prints

    steps_per_s=<steps per second> breakage_share=<time in the breakage check / all engines>
    projected_full_run_h=<projection>

The projection extrapolates the plate's travel: a run ends near the gap ``--final-gap``
(as a fraction of the grain diameter; default 0.09, where the full GB runs without mass
scaling ended: 0.14 mm of 1.54 mm), so projected = elapsed x (1 - final gap) / (travel so far
/ d0), a lower bound when late steps cost more (more fragments, more contacts, a shorter
time step) than the first ones: the unscaled GB runs took 3.3 h where 10 minutes of this
benchmark projected 0.4 h. ``--density-scaling`` measures a mass-scaled run.
"""
import time

from ..scenarios import crushing
from . import options


def main(argv: list) -> int:
    """Run the benchmark; the last line printed is the measures.

    Parameters
    ----------
    argv : list of str

    Returns
    -------
    int
        Exit status.
    """
    ap = options.parser("The speed of a full crushing run and the share of the breakage check.")
    ap.add_argument("--seconds", type=float, default=600.0, help="wall time measured [s] (default 600)")
    ap.add_argument("--final-gap", type=float, default=0.09, help="gap at the end of a run per d0 (default 0.09)")
    options.add_quantity(ap, "density-scaling", 1.0)
    ap.add_argument("--preset", choices=("full", "small"), default="full", help="crushing preset (default full)")
    args = ap.parse_args(argv)
    options.start_yade(args)
    from yade import O
    inputs = crushing.CrushingInputs(preset=args.preset, density_scaling=args.density_scaling)
    c = crushing.Crushing(inputs)
    c._start()
    O.timingEnabled = True
    gap0, it0, t0 = c.gap(), O.iter, time.time()
    while time.time() - t0 < args.seconds and not c.state["done"]:
        O.run(1000, True)
    elapsed = time.time() - t0
    times = {getattr(e, "label", "") or e.__class__.__name__: e.execTime * 1e-9 for e in O.engines}
    total = sum(times.values())
    share = times.get("crushing_breakage", 0.0) / total if total else float("nan")
    travel = (gap0 - c.gap()) / inputs.diameter
    projected = elapsed * (1 - args.final_gap) / travel / 3600 if travel > 0 else float("nan")
    print(", ".join(f"{k} {v / max(1, O.iter - it0) * 1e6:.0f} us/step" for k, v in times.items()))
    print(f"{O.iter - it0} steps in {elapsed:.0f} s, travel {travel * 100:.1f} % of d0, "
          f"{len(c.grain_ids())} fragments after {len(c.breakage.events)} breaks, dt {O.dt:.3g} s, "
          f"{O.numThreads} thread(s)")
    print(f"steps_per_s={(O.iter - it0) / elapsed:.4g} breakage_share={share:.4f} projected_full_run_h={projected:.3g}")
    return 0
