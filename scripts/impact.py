"""Normal impact of a steel sphere on the indentable surface (paper Sec. 3.2-3.3).

    yade -n -x scripts/impact.py [--rs MM] [--ov OV] [--velocity M/S] [--hardness GPA]
                                 [--elastic] [--out FILE.h5] [--plot FILE.png]

Writes an HDF5 file (path-force curve, I_V(t), A_y(t), final plastic depth of every grid
sphere with x, y, all inputs and versions) and, with --plot, a PNG of the run.
"""
import argparse
import inspect
import os
import sys
import time

# Under `yade -x`, __file__ is /usr/bin/yade; the code object's filename is this script.
_HERE = os.path.dirname(os.path.abspath(inspect.getsourcefile(lambda: 0) or sys.argv[0]))
REPO = os.path.dirname(_HERE)
sys.path.insert(0, os.path.join(REPO, "src"))

from surfindent import yadeenv  # noqa: E402

yadeenv.ensure_importable()
from surfindent import h5out, impact, plots  # noqa: E402


def parse(argv):
    ap = argparse.ArgumentParser(description="Normal impact of a steel sphere on the indentable surface.")
    ap.add_argument("--rs", type=float, default=0.25, help="grid sphere radius rs [mm] (default 0.25)")
    ap.add_argument("--ov", type=float, default=2.0, help="grid overlap factor ov >= 1 [-] (default 2)")
    ap.add_argument("--velocity", type=float, default=20.0, help="impact speed V > 0 [m/s] (default 20)")
    ap.add_argument("--hardness", type=float, default=1.7, help="hardness H > 0 [GPa] (default 1.7)")
    ap.add_argument("--radius", type=float, default=10.0, help="indenter radius R_p [mm] (default 10)")
    ap.add_argument("--elastic", action="store_true", help="rigid grid: no plastic flow")
    ap.add_argument("--plane", action="store_true", help="smooth (Hertzian) plane instead of a grid")
    ap.add_argument("--dt-safety", type=float, default=0.3,
                    help="time step as a fraction of YADE's PWaveTimeStep, in (0, 1] (default 0.3)")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    ap.add_argument("--out", default=os.path.join(REPO, "out", "impact.h5"), help="HDF5 output file")
    ap.add_argument("--plot", default=None, help="PNG figure of the run (default: none)")
    args = ap.parse_args(argv)
    try:
        inputs = impact.ImpactInputs(rs=args.rs * 1e-3, ov=args.ov, velocity=args.velocity,
                                     hardness=args.hardness * 1e9, indenter_radius=args.radius * 1e-3,
                                     elastic=args.elastic, plane=args.plane, dt_safety=args.dt_safety)
    except ValueError as e:
        ap.error(str(e))
    return args, inputs


def main(argv):
    args, inputs = parse(argv)
    start = time.time()
    def progress(it, rec):
        print(f"step {it}: displacement {rec['displacement'][-1] * 1e3:.4f} mm, force {rec['force'][-1]:.4g} N, "
              f"I_V {rec['indentation_volume'][-1] * 1e9:.4g} mm³", flush=True)
    result = impact.run(inputs, progress=None if args.quiet else progress)
    wall = time.time() - start
    theory = inputs.theory_volume() if inputs.plastic else None
    arrays = {k: result[k] for k in ("time", "displacement", "force", "indentation_volume", "yield_area",
                                     "velocity", "x", "y", "final_depth")}
    h5out.write_results(args.out, arrays, inputs=impact.inputs_dict(inputs), units=dict(
        time="s", displacement="m", force="N", indentation_volume="m^3", yield_area="m^2", velocity="m/s",
        x="m", y="m", final_depth="m"), scalars=dict(dt=result["dt"], steps=result["steps"],
                                                       wall_time_s=wall, area_per_sphere=result["area_per_sphere"],
                                                       n_spheres=result["n_spheres"],
                                                       plastic_work=result["plastic_work"]))
    print(f"{result['n_spheres']} grid spheres, {result['steps']} steps of {result['dt']:.3g} s, {wall:.1f} s wall")
    print(f"max force {result['force'].max():.4g} N, max displacement {result['displacement'].max() * 1e3:.4f} mm")
    if theory is not None:
        iv = result["indentation_volume"][-1]
        print(f"I_V = {iv * 1e9:.4f} mm³, eq. 10: {theory * 1e9:.4f} mm³ ({(iv / theory - 1) * 100:+.1f} %)")
    if args.plot:
        os.makedirs(os.path.dirname(os.path.abspath(args.plot)), exist_ok=True)
        plots.impact_summary(result, inputs, args.plot, theory)
        print(f"figure: {args.plot}")
    print(f"results: {args.out}")


if __name__ == "__main__":
    main(sys.argv[1:])
