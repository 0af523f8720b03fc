"""``scripts/crushing.py``: one sand grain crushed between two steel plates up to 900 MPa (paper Sec. 5).

Writes an HDF5 file (the records along the run, each plate's depth map, the fragments and their clusters, the
breakage events, the overlap ratios, the measures, inputs, versions) and, with --plot, the paper's Fig. 14 for this
run. Checkpoints every 50,000 steps into --checkpoint-dir (default beside --out): killed and started again with the
same command, a run resumes from the last one. Progress: load against the target, gap, fragments, steps per second."""
import os

from ..io import checkpoint_files
from ..models import inputs as input_specs
from ..paths import OUT
from ..scenarios import crushing
from . import command, options, outputs


def parse(argv: list) -> tuple:
    """The command line, checked: ``(args, inputs)`` (a ``CrushingInputs``); exits with 2 on bad input."""
    ap = options.parser("One sand grain crushed between two steel plates up to 900 MPa (paper Sec. 5).")
    options.add_inputs(ap, crushing.CrushingInputs)
    outputs.add_output(ap, None, "HDF5 output", "out/crushing/<run>.h5")
    ap.add_argument("--plot", default=None, help="PNG of Fig. 14 for this run (default: none)")
    outputs.add_vtk(ap)
    options.add_checkpoints(ap, 50000)
    ap.add_argument("--final-state", action="store_true",
                    help="also write the final state (scene and records) into <out without .h5>.final, the start "
                         "of scripts/shear.py (default: none)")
    options.add_quiet(ap)
    options.add_threads(ap)
    args = ap.parse_args(argv)
    inputs = options.inputs_from(ap, crushing.CrushingInputs, args)
    if args.out is None:
        args.out = os.path.join(OUT, "crushing", run_name(inputs) + ".h5")
    if args.checkpoint_dir is None:
        args.checkpoint_dir = checkpoint_files.folder_for(args.out)
    outputs.check_run_outputs(ap, args)
    args.vtk_request = outputs.vtk_request(ap, args, os.path.splitext(os.path.basename(args.out))[0],
                                           resumes=checkpoint_files.saved_step(args.checkpoint_dir) is not None)
    return args, inputs


def run_name(inputs: crushing.CrushingInputs) -> str:
    """The default file name of a run, the tags of its inputs (:func:`surfindent.models.inputs.run_name`):
    ``<sand>_<preset>_<rigid|H<GPa>>_<wet|dry>``, then the inputs that differ from their defaults (``_plate15``,
    ``_uneven``, ``_mass10``...)."""
    return input_specs.run_name(inputs)


def progress_line(p: dict, target: float) -> str:
    """A progress line of :class:`~surfindent.scenarios.crushing.Crushing` from its progress record ``p``; ``target`` is
    the target load [N]."""
    return (f"step {p['iteration']}: load {p['load']:.4g} N of {target:.4g} N ({100 * p['fraction']:.0f} %), "
            f"gap {p['gap'] * 1e3:.4f} mm, {p['fragments']} fragments ({p['events']} breaks), {p['phase']}, "
            f"{p['steps_per_s']:.0f} steps/s, {p['elapsed_s'] / 60:.1f} min")


def start(args, inputs: crushing.CrushingInputs) -> crushing.Crushing:
    """The run of a parsed command line.

    Parameters
    ----------
    args : argparse.Namespace"""
    target = inputs.target_force
    return crushing.Crushing(inputs, checkpoint_dir=args.checkpoint_dir, checkpoint_every=args.checkpoint_every,
                             vtk=args.vtk_request,
                             progress=None if args.quiet else lambda p: print(progress_line(p, target), flush=True))


def summary(result, wall_s: float) -> list:
    """What a crushing prints after its file is written (lines); ``wall_s`` is this process's wall time [s].

    Parameters
    ----------
    result : RunResult"""
    s = result.scalars
    agglomerate = result.inputs.get("grain") == "agglomerate"
    lines = [f"{s['steps']} steps, {s['wall_time_s']:.0f} s wall ({wall_s:.0f} s in this process); {s['fragments']} "
             f"fragments after {s['events']} {'broken grain bonds' if agglomerate else 'breaks'}",
             f"bottom plate: max depth {s['max_depth_bottom'] * 1e6:.1f} µm, I_V {s['iv_bottom'] * 1e9:.4g} mm³; "
             f"cluster {s['cluster_length'] * 1e3:.3f} mm long; plates touch: {s['plates_touch']}"]
    if s.get("cluster_after_unload_share") == s.get("cluster_after_unload_share"):      # not NaN: it was unloaded
        lines.append(f"unloaded: the heaviest bonded cluster holds {100 * s['cluster_after_unload_share']:.1f} % of "
                     f"the mass (fastest fragment {s['unload_rest_speed']:.3g} m/s at the end of the rest)")
    from ..reports import smoke
    if smoke.is_smoke_test(result.inputs["preset"]):
        lines.append(smoke.PRINTED)
    return lines


def plot(args) -> None:
    """Fig. 14 of the run, ``args.plot``, from its file ``args.out``.

    Parameters
    ----------
    args : argparse.Namespace"""
    from ..io.readers import read_run
    from ..reports.crushing_figures import fig14
    fig14([read_run(args.out)], args.plot)


def main(argv: list) -> int:
    """Run one crushing from the command line; returns the exit status."""
    return command.run_scenario(argv, parse, start, summary, plot)
