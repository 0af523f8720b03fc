"""``scripts/bench_crushing.py``: the speed of a crushing run, phase by phase, and what a whole run costs.

A crushing's steps do not cost the same: the first ones (one grain, a few fragments, the long time step) run
thousands per second, the late ones (thousands of fragments and contacts) a few hundred. So the benchmark
measures phases, each for --seconds of wall time with YADE's engine timers on: ``start`` (from step 0) and one
per ``--checkpoint DIR`` (a run's checkpoint folder, copied first so that a run going on there is not
disturbed; the options must be the run's). It prints one line per phase and last

    steps_per_s=<steps per second over all phases> breakage_share=<breakage check / all engines>
    projected_full_run_h=<projection> phases=<the phases measured>

The projection integrates the cost of a step over a finished run's step profile (``--profile FILE.h5``, a run file of
the same options, else a line names the inputs it differs in; default the committed final state's file of the run's
name in data/states/crushing/, if there is one and it was made with the same inputs: the committed runs of the
earlier model, one sphere that splits, bear today's default names and are no agglomerate's profile): each recorded
interval of that run costs its steps times the time per step measured at its number of fragments, interpolated
linearly between the phases measured and held constant beyond them. The projection is a lower bound when the profile
reaches more fragments than the last phase measured (said on a line of its own), and nan without a profile. The
unloading test (``--no-unload`` off) is not in the profile's records and comes on top. ``--threads 1`` and
``--threads 2`` on the same checkpoint measure what a second thread gives."""
import math
import os
import tempfile
import time

import numpy as np

from .. import paths
from ..errors import UserError
from ..io import checkpoint_files
from ..io.readers import read_run
from ..models.inputs import specs
from ..scenarios.crushing import Crushing, CrushingInputs
from ..scenarios.crushing_scene import inputs_from_dict
from . import options
from .crushing import run_name

STATES = os.path.join(paths.DATA, "states", "crushing")


def projected_seconds(profile_steps, profile_fragments, phase_fragments, phase_speeds) -> float:
    """Wall time of a run with this step profile at the measured speeds.

    Parameters
    ----------
    profile_steps : array_like
        The finished run's recorded iterations, increasing [steps].
    profile_fragments : array_like
        Its number of fragments at each record [-].
    phase_fragments, phase_speeds : array_like
        The number of fragments [-] and the speed [steps/s] of each phase measured.

    Returns
    -------
    float
        sum over the profile's intervals of steps x time per step [s], the time per step (1 / speed)
        interpolated linearly in the number of fragments between the phases, constant beyond them;
        the interval before the first record at the first record's fragments.
    """
    steps = np.diff(np.concatenate([[0], np.asarray(profile_steps, dtype=float)]))
    order = np.argsort(phase_fragments)
    cost = np.interp(np.asarray(profile_fragments, dtype=float), np.asarray(phase_fragments, dtype=float)[order],
                     1.0 / np.asarray(phase_speeds, dtype=float)[order])
    return float(np.sum(steps * cost))


def _profile(path):
    """A finished crushing run's step profile and inputs: ``((iterations, fragments), inputs)``; ValueError for
    another scenario's file, UserError for one not complete."""
    run = read_run(path)
    return (run["iteration"], run["n_fragments"]), inputs_from_dict(run["inputs"])


def profile_differences(theirs: CrushingInputs, inputs: CrushingInputs) -> list:
    """The inputs of a profile's run (``theirs``) that differ from ``inputs``, each as ``name: the profile's value`` in
    the fields' order (empty: the same run)."""
    return [f"{name}: {getattr(theirs, name)}" for name in specs(inputs)
            if getattr(theirs, name) != getattr(inputs, name)]


def _measure(c, seconds):
    """Run ``c`` for ``seconds`` of wall time; returns (steps, elapsed [s], engine times [s])."""
    from yade import O
    before = {id(e): e.execTime for e in O.engines}
    it0, t0 = O.iter, time.time()
    while time.time() - t0 < seconds and not c.state["done"]:
        O.run(1000, True)
    times = {getattr(e, "label", "") or e.__class__.__name__: (e.execTime - before.get(id(e), 0)) * 1e-9
             for e in O.engines}
    return O.iter - it0, time.time() - t0, times


def main(argv: list) -> int:
    """Run the benchmark (the last line printed is the measures); returns the exit status."""
    ap = options.parser("The speed of a crushing run, phase by phase, and what a whole run costs.")
    ap.add_argument("--seconds", type=float, default=300.0, help="wall time measured per phase [s] (default 300)")
    options.add_inputs(ap, CrushingInputs)
    ap.add_argument("--checkpoint", action="append", default=[], metavar="DIR",
                    help="also measure from this checkpoint folder of a run with these options "
                         "(repeatable; default: none)")
    ap.add_argument("--profile", default=None, metavar="FILE",
                    help="a finished run's file of these options, for the projection (default: "
                         "data/states/crushing/<run name>.h5 if it exists)")
    ap.add_argument("--no-start", action="store_true", help="do not measure the start (only the checkpoints)")
    options.add_threads(ap)
    args = ap.parse_args(argv)
    if not (math.isfinite(args.seconds) and args.seconds > 0):
        ap.error(f"--seconds must be a positive number of seconds, got {args.seconds!r}")
    for folder in args.checkpoint:
        if checkpoint_files.saved_step(folder) is None:
            ap.error(f"--checkpoint {os.path.abspath(folder)} holds no checkpoint")
        if "checkpoint_every" not in checkpoint_files.saved_key(folder):     # what save_final_state writes
            ap.error(f"--checkpoint {os.path.abspath(folder)} is of a finished run (its final state): nothing is "
                     "left to measure; give the checkpoint folder of a run going on or stopped (<out>.ckpt)")
    if args.no_start and not args.checkpoint:
        ap.error("--no-start needs a --checkpoint")
    inputs = options.inputs_from(ap, CrushingInputs, args)
    profile = args.profile or os.path.join(STATES, run_name(inputs) + ".h5")
    why = f"{os.path.abspath(profile)} does not exist; --profile gives one"
    if args.profile is not None and not os.path.isfile(profile):
        ap.error(f"--profile {os.path.abspath(profile)}: no such file")
    try:
        steps_profile, theirs = _profile(profile) if os.path.isfile(profile) else (None, None)
        other = profile_differences(theirs, inputs) if theirs is not None else []
    except (OSError, KeyError, ValueError, UserError) as e:
        ap.error(f"--profile {os.path.abspath(profile)} is not a crushing run file ({e})")
    if other and args.profile is None:     # the committed run of this name is of another model: not this run's steps
        why = f"{os.path.relpath(profile)} is a run of other inputs ({', '.join(other)}); --profile gives one"
        steps_profile = None
    elif other:
        print(f"the profile's run differs from these inputs in {', '.join(other)}: its steps stand for this run's")
    options.start_yade(args)
    from yade import O
    O.timingEnabled = True
    phases, totals = [], {}
    for folder in ([] if args.no_start else [None]) + args.checkpoint:
        with tempfile.TemporaryDirectory(prefix="bench-crushing-") as copy:
            try:
                saved = checkpoint_files.copy_latest(folder, copy) if folder else None
            except FileNotFoundError:
                ap.error(f"the checkpoint in {os.path.abspath(folder)} was replaced while it was copied: run again")
            every = checkpoint_files.saved_key(saved).get("checkpoint_every", 1) if saved else 1
            c = Crushing(inputs, checkpoint_dir=saved, checkpoint_every=every)   # the interval it was made with
            try:
                c.begin()
            except ValueError as e:   # a checkpoint of another run: named by the folder typed, not the copy
                ap.error(str(e).replace(copy, os.path.abspath(folder or "")))
            c.checkpoint_dir = None
        if c.state["done"]:
            ap.error(f"--checkpoint {os.path.abspath(folder)} is of a finished run (step {O.iter}): nothing is "
                     "left to measure; give a checkpoint saved before the end")
        name, from_step = "start" if folder is None else f"step{O.iter}", O.iter
        steps, elapsed, times = _measure(c, args.seconds)
        for k, v in times.items():
            totals[k] = totals.get(k, 0.0) + v
        fragments = c.fragment_count()
        phases.append((name, steps, elapsed, fragments))
        print(f"{name}: {steps} steps from step {from_step} in {elapsed:.0f} s ({steps / elapsed:.4g} steps/s), "
              f"{fragments} fragments after {c.breaks()} breaks, {len(O.bodies)} bodies, "
              f"{len(O.interactions)} contacts, dt {O.dt:.3g} s, gap {c.gap() * 1e3:.4g} mm, "
              f"{O.numThreads} thread(s)")
    all_steps = sum(p[1] for p in phases)
    print(", ".join(f"{k} {v / max(1, all_steps) * 1e6:.0f} us/step" for k, v in totals.items()))
    total = sum(totals.values())
    share = totals.get("crushing_breakage", 0.0) / total if total else float("nan")
    measured = [p for p in phases if p[1] > 0]
    projected = float("nan")
    if steps_profile is None:
        print(f"no projection: no run profile ({why})")
    elif measured:
        iterations, fragments = steps_profile
        projected = projected_seconds(iterations, fragments, [p[3] for p in measured],
                                      [p[1] / p[2] for p in measured]) / 3600
        print(f"projection over {os.path.relpath(profile)}: {int(iterations[-1])} steps, up to "
              f"{int(fragments.max())} fragments"
              + (f"; a lower bound: the phases measured reach {max(p[3] for p in measured)} fragments"
                 if fragments.max() > max(p[3] for p in measured) else "")
              + ("; the unloading test comes on top" if inputs.unload else ""))
    speed = all_steps / sum(p[2] for p in phases) if phases else float("nan")
    print(f"steps_per_s={speed:.4g} breakage_share={share:.4f} projected_full_run_h={projected:.3g} "
          f"phases={','.join(p[0] for p in phases)}")
    return 0
