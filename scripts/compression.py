"""Granular compression of a sand sample on the indentable surface (paper Sec. 3.4-3.5).

    yade -n -x scripts/compression.py [--mode plastic|elastic|plane] [--hardness GPA]
        [--rs MM] [--ov OV] [--sand GB|AT] [--preset full|small] [--sample FILE.h5]
        [--out FILE.h5] [--plot FILE.png] [--checkpoint-dir DIR]

The sample (data/samples/<sand>_<preset>_seed<seed>.h5) is made first if it does not exist
(scripts/make_sample.py does only that). The run writes checkpoints into --checkpoint-dir
(default: beside --out); killed and started again with the same command, it resumes from
the last one. Progress: loading path reached, force, I_V, steps per second, time left.
Run with `yade -j2` to use both cores of this machine.
"""
import argparse
import inspect
import os
import sys
import time

_HERE = os.path.dirname(os.path.abspath(inspect.getsourcefile(lambda: 0) or sys.argv[0]))
REPO = os.path.dirname(_HERE)
sys.path.insert(0, os.path.join(REPO, "src"))

from surfindent import yadeenv  # noqa: E402

yadeenv.ensure_importable()
from surfindent import checkpoint, compression, h5out, plots_compression, sample  # noqa: E402


def parse(argv):
    ap = argparse.ArgumentParser(description="Granular compression of a sand sample on the indentable surface.")
    ap.add_argument("--mode", choices=compression.MODES, default="plastic",
                    help="plastic: flow rule (default); elastic: rigid grid; plane: smooth floor")
    ap.add_argument("--hardness", type=float, default=5.0, help="hardness H > 0 [GPa] (plastic; default 5)")
    ap.add_argument("--rs", type=float, default=0.15, help="grid sphere radius rs [mm] (default 0.15)")
    ap.add_argument("--ov", type=float, default=2.0, help="grid overlap factor ov >= 1 [-] (default 2)")
    ap.add_argument("--sand", choices=sorted(sample.SANDS), default="GB", help="sand type (default GB)")
    ap.add_argument("--preset", choices=("full", "small"), default="full",
                    help="sample size: full (3 mm box, ~16,000 spheres) or small (1 mm box, ~1,800)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the sample (default 1)")
    ap.add_argument("--sample", default=None, help="sample file (default: data/samples/<sand>_<preset>_seed<seed>.h5, "
                                                   "made first if missing)")
    ap.add_argument("--path", type=float, default=0.22, help="loading path [mm] (default 0.22)")
    defaults = compression.CompressionInputs
    ap.add_argument("--inertial", type=float, default=defaults.inertial,
                    help=f"inertial number that sets the plane speed, in (0, 0.1] (default {defaults.inertial:g})")
    ap.add_argument("--dt-safety", type=float, default=defaults.dt_safety,
                    help=f"safety factor of the stiffness-based time step, in (0, 1] (default {defaults.dt_safety:g})")
    ap.add_argument("--full-grid", action="store_true", help="build the whole 1 cm x 1 cm plate (no trimming)")
    ap.add_argument("--out", default=None, help="HDF5 output (default out/compression/<run>.h5)")
    ap.add_argument("--plot", default=None, help="PNG figure of the run (default: none)")
    ap.add_argument("--checkpoint-dir", default=None, help="checkpoint folder (default: <out without .h5>.ckpt)")
    ap.add_argument("--checkpoint-every", type=int, default=20000, help="steps between checkpoints (default 20000)")
    ap.add_argument("--keep-checkpoint", action="store_true", help="keep the checkpoint after a finished run")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    args = ap.parse_args(argv)
    path = args.sample or sample.default_path(args.preset, args.sand, args.seed)
    if args.checkpoint_every < 1:
        ap.error("--checkpoint-every must be >= 1")
    if args.sample and not os.path.exists(args.sample):
        ap.error(f"--sample {args.sample} does not exist (make_sample.py makes samples)")
    try:
        inputs = compression.CompressionInputs(sample=path, rs=args.rs * 1e-3, ov=args.ov, mode=args.mode,
                                               hardness=args.hardness * 1e9, loading_path=args.path * 1e-3,
                                               inertial=args.inertial, dt_safety=args.dt_safety,
                                               full_grid=args.full_grid)
    except ValueError as e:
        ap.error(str(e))
    if args.out is None:
        args.out = os.path.join(REPO, "out", "compression", run_name(inputs, args) + ".h5")
    if args.checkpoint_dir is None:
        args.checkpoint_dir = os.path.splitext(args.out)[0] + ".ckpt"
    return args, inputs


def run_name(inputs, args):
    grid = "plane" if inputs.mode == "plane" else f"rs{args.rs:g}_ov{args.ov:g}"
    mode = f"H{args.hardness:g}" if inputs.mode == "plastic" else inputs.mode
    return f"{args.sand}_{args.preset}_{grid}_{mode}"


def progress_line(p):
    eta = p["eta_s"]
    eta_txt = f"{eta / 60:.1f} min left" if eta == eta else "time left unknown"
    return (f"step {p['iteration']}: path {p['path'] * 1e3:.4f} mm ({100 * p['fraction']:.1f} %), "
            f"force {p['force']:.4g} N, I_V {p['indentation_volume'] * 1e9:.4g} mm³, "
            f"{p['steps_per_s']:.0f} steps/s, {eta_txt}")


def main(argv):
    args, inputs = parse(argv)
    if not os.path.exists(inputs.sample):
        print(f"sample {inputs.sample} does not exist: making it (preset {args.preset}, sand {args.sand}, "
              f"seed {args.seed})", flush=True)
        prep = sample.PrepInputs(preset=args.preset, sand=args.sand, seed=args.seed)
        made = sample.prepare(prep, progress=None if args.quiet else lambda m: print(m, flush=True),
                              checkpoint_dir=os.path.splitext(inputs.sample)[0] + ".ckpt")
        sample.save(inputs.sample, made, prep)
    start = time.time()
    run = compression.Compression(inputs, checkpoint_dir=args.checkpoint_dir, checkpoint_every=args.checkpoint_every,
                                  progress=None if args.quiet else lambda p: print(progress_line(p), flush=True))
    run.run()
    if run.resumed_from is not None:
        print(f"resumed from the checkpoint at step {run.resumed_from}")
    datasets, groups, scalars = run.results()
    units = dict(compression.UNITS, grid_x="m", grid_y="m")
    h5out.write_results(args.out, datasets, inputs=compression.inputs_dict(inputs, run.smp), units=units,
                        groups=groups, scalars=scalars)
    if not args.keep_checkpoint:
        checkpoint.clear(args.checkpoint_dir)
    print(f"{scalars['n_grains']} grains, {scalars['n_grid_spheres']} grid spheres, {scalars['steps']} steps, "
          f"{scalars['wall_time_s']:.0f} s wall ({time.time() - start:.0f} s in this process)")
    print(f"final: path {datasets['path'][-1] * 1e3:.4f} mm, force {datasets['force'][-1]:.5g} N, "
          f"I_V {datasets['indentation_volume'][-1] * 1e9:.5g} mm³")
    if args.plot:
        plots_compression.compression_run(args.out, args.plot)
        print(f"figure: {args.plot}")
    print(f"results: {args.out}")


if __name__ == "__main__":
    main(sys.argv[1:])
