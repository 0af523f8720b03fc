"""Hardness calibration by spherical indentation (paper Sec. 4): simulate, fit, plot.

    yade -n -x scripts/calibration.py run [--hardness 1.5 2 2.5 3 3.5] [--loads N ...]
                                          [--rs MM] [--ov OV] [--speed-factor F] [--out FILE.h5]
    yade -n -x scripts/calibration.py fit --measurements FILE.csv [--simulated FILE.h5]
                                          [--min-load N]
    yade -n -x scripts/calibration.py plot [--measurements FILE.csv] [--simulated FILE.h5] [--out FILE.png]
    yade -n -x scripts/calibration.py synthetic [--hardness-true GPA]   # a labelled SYNTHETIC data set

``run`` simulates the R260 test (8.73 mm ball, loads 100..7500 N) once per hardness and
writes an HDF5 file (one group per H) and a CSV beside it (hardness_GPa, load_N, depth_mm,
diameter_mm). ``fit`` finds H by least squares on the depth (and, separately, on the
diameter) over the loads at and above --min-load, from a measurement CSV (load_N, depth_mm,
diameter_mm, repetition). ``plot`` draws the paper's Fig. 13. ``fit`` and ``plot`` need no
YADE and also run with plain python3.
"""
import argparse
import csv
import inspect
import os
import sys
import time

_HERE = os.path.dirname(os.path.abspath(inspect.getsourcefile(lambda: 0) or sys.argv[0]))
REPO = os.path.dirname(_HERE)
sys.path.insert(0, os.path.join(REPO, "src"))

import h5py  # noqa: E402
import numpy as np  # noqa: E402

from surfindent import calibration, h5out  # noqa: E402

RESULTS = os.path.join(REPO, "data", "results", "calibration")
DEFAULT_H5 = os.path.join(RESULTS, "calibration.h5")


def parse(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="simulate the indentation test for several H")
    r.add_argument("--hardness", type=float, nargs="+", default=[h / 1e9 for h in calibration.HARDNESSES],
                   help="hardness values H [GPa] (default 1.5 2 2.5 3 3.5)")
    r.add_argument("--loads", type=float, nargs="+", default=list(calibration.LOADS),
                   help="increasing load levels [N] (default 100 ... 7500)")
    r.add_argument("--rs", type=float, default=calibration.CHOSEN_GRID[0] * 1e3, help="grid sphere radius [mm]")
    r.add_argument("--ov", type=float, default=calibration.CHOSEN_GRID[1], help="grid overlap factor [-]")
    r.add_argument("--speed-factor", type=float, default=1.0,
                   help="ball speed relative to the quasi-static criterion (default 1)")
    r.add_argument("--out", default=DEFAULT_H5, help="HDF5 output (a CSV is written beside it)")
    f = sub.add_parser("fit", help="fit H to measured depths and diameters")
    f.add_argument("--measurements", required=True, help="CSV: load_N, depth_mm, diameter_mm, repetition")
    f.add_argument("--simulated", default=DEFAULT_H5, help="HDF5 of 'run'")
    f.add_argument("--min-load", type=float, default=2000.0, help="fit loads >= this [N] (default 2000)")
    y = sub.add_parser("synthetic", help="make a SYNTHETIC measurement CSV (not measured data) for a known H")
    y.add_argument("--hardness-true", type=float, default=2.3, help="H used to make the data [GPa] (default 2.3)")
    y.add_argument("--repetitions", type=int, default=2, help="indents per load (default 2)")
    y.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    y.add_argument("--out", default=os.path.join(RESULTS, "synthetic_measurements.csv"), help="CSV output")
    p = sub.add_parser("plot", help="draw Fig. 13")
    p.add_argument("--measurements", help="CSV of measurements to add (optional)")
    p.add_argument("--simulated", default=DEFAULT_H5, help="HDF5 of 'run'")
    p.add_argument("--out", default=os.path.join(RESULTS, "fig13.png"), help="PNG output")
    args = ap.parse_args(argv)
    if args.command == "run":
        try:
            args.inputs = [calibration.CalibrationInputs(hardness=h * 1e9, loads=tuple(args.loads), rs=args.rs * 1e-3,
                                                         ov=args.ov, speed_factor=args.speed_factor)
                           for h in args.hardness]
        except ValueError as e:
            ap.error(str(e))
    return args


def run(args):
    from surfindent import yadeenv
    yadeenv.ensure_importable()
    groups, rows, start = {}, [], time.time()
    for inputs in args.inputs:
        t = time.time()
        r = calibration.run(inputs)
        name = f"H{inputs.hardness / 1e9:g}"
        groups[name] = {k: r[k] for k in ("load", "force", "depth", "diameter", "ball_displacement", "x", "y",
                                           "final_depth")}
        groups[name]["hardness"] = np.array(inputs.hardness)
        groups[name]["speed"] = np.array(r["speed"])
        groups[name]["wall_time_s"] = np.array(time.time() - t)
        print(f"H = {inputs.hardness / 1e9:g} GPa: {r['n_spheres']} spheres, {r['steps']} steps, ball at "
              f"{r['speed']:.3g} m/s, {time.time() - t:.1f} s; at {r['load'][-1]:g} N depth "
              f"{r['depth'][-1] * 1e3:.4f} mm, diameter {r['diameter'][-1] * 1e3:.3f} mm", flush=True)
        rows += [(inputs.hardness / 1e9, L, d * 1e3, D * 1e3) for L, d, D in zip(r["load"], r["depth"], r["diameter"])]
    first = args.inputs[0]
    h5out.write_results(args.out, {}, inputs={**calibration.inputs_dict(first),
                                              "hardness": [i.hardness for i in args.inputs]},
                        groups=groups, scalars=dict(wall_time_s=time.time() - start))
    csv_path = os.path.splitext(args.out)[0] + ".csv"
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["hardness_GPa", "load_N", "depth_mm", "diameter_mm"])
        w.writerows([[f"{v:.6g}" for v in row] for row in rows])
    print(f"results: {args.out}, {csv_path}")


def read_simulated(path):
    """{H [Pa]: dict(load, depth, diameter)} from the HDF5 of ``run``."""
    if not h5out.is_complete(path):
        sys.exit(f"calibration: {path} is not a complete result of 'calibration.py run'")
    out = {}
    with h5py.File(path, "r") as f:
        for name, g in f.items():
            if name.startswith("H"):
                out[float(g["hardness"][()])] = {k: g[k][()] for k in ("load", "depth", "diameter")}
    return dict(sorted(out.items()))


def fit(args):
    from surfindent import hardness_fit, profilometry
    sim = read_simulated(args.simulated)
    meas = profilometry.read_measurements_csv(args.measurements)
    loads = np.array([m.load for m in meas])
    for quantity in ("depth", "diameter"):
        values = np.array([getattr(m, quantity) for m in meas])
        curves = {h: (c["load"], c[quantity]) for h, c in sim.items()}
        res = hardness_fit.fit_hardness(loads, values, curves, min_load=args.min_load)
        print(f"H from {quantity}: {res.hardness / 1e9:.3f} GPa, 95 % interval "
              f"[{res.ci_low / 1e9:.3f}, {res.ci_high / 1e9:.3f}] GPa ({res.n_points} points at >= "
              f"{args.min_load:g} N, residual RMS {res.residual_rms * 1e3:.4f} mm)")
    print("(the interval reflects the scatter of the measurements only; interpolating between the simulated "
          "H values adds about 1 % for a 0.5 GPa spacing)")


def synthetic(args):
    """Simulate the grid at a known H, turn each depth into a synthetic profilometer scan of
    a spherical cap (3 µm roughness, tilt, offset, 500 nm resolution), and read the scans
    back with the profilometry reader: the CSV is what a measurement campaign would give."""
    from surfindent import profilometry, yadeenv
    yadeenv.ensure_importable()
    h_true = args.hardness_true * 1e9
    r = calibration.run(calibration.CalibrationInputs(hardness=h_true))
    rng = np.random.default_rng(args.seed)
    rows = []
    for load, depth in zip(r["load"], r["depth"]):
        if depth < 5 * 3e-6:   # indents shallower than 5 Rq are not resolved in the scan
            continue
        for rep in range(1, args.repetitions + 1):
            cloud = profilometry.synthetic_cloud(depth, ball_radius=calibration.BALL_RADIUS,
                                                 tilt=tuple(rng.uniform(-0.02, 0.02, 2)), offset=rng.uniform(-1e-3, 1e-3),
                                                 roughness_rq=3e-6, z_step=500e-9, seed=int(rng.integers(1 << 31)))
            m = profilometry.analyse_indent(cloud.x, cloud.y, cloud.z)
            rows.append(profilometry.Measurement(load, m.depth_fit, m.diameter, rep, "synthetic"))
    profilometry.write_measurements_csv(args.out, rows, header=(
        f"SYNTHETIC example, not measured: grid simulation at H = {args.hardness_true:g} GPa, depths turned into "
        f"synthetic scans (3 um roughness, seed {args.seed}) and read back (depth = cap-fit depth, diameter = rim "
        "at -Rq)"))
    print(f"synthetic measurements (not measured data): {args.out}")


def plot(args):
    from surfindent import plots
    sim = read_simulated(args.simulated)
    meas = None
    if args.measurements:
        from surfindent import profilometry
        meas = profilometry.read_measurements_csv(args.measurements)
    plots.calibration_fig13(sim, meas, calibration.BALL_RADIUS, args.out)
    print(f"figure: {args.out}")


def main(argv):
    args = parse(argv)
    {"run": run, "fit": fit, "synthetic": synthetic, "plot": plot}[args.command](args)


if __name__ == "__main__":
    main(sys.argv[1:])
