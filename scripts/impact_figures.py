"""The paper's Figs. 5, 6a and 6b from the impact sweep, one command each.

    python3 scripts/impact_figures.py summarize [--runs-dir out/impact]
    python3 scripts/impact_figures.py fig5|fig6a|fig6b|all

``summarize`` reads the run files of ``scripts/impact_sweep.py`` and writes the small files
committed under data/results/impact/: ``impact_summary.h5`` (per run: inputs, versions,
final I_V, eq. 10, maxima, wall time, and the path-force curve thinned to at most 2000
points) and ``impact_runs.csv`` (one line per run). The figure commands read only that
summary, so they work on a fresh clone.
"""
import argparse
import csv
import glob
import inspect
import json
import os
import sys

_HERE = os.path.dirname(os.path.abspath(inspect.getsourcefile(lambda: 0) or sys.argv[0]))
REPO = os.path.dirname(_HERE)
sys.path.insert(0, os.path.join(REPO, "src"))

import h5py  # noqa: E402
import numpy as np  # noqa: E402

from surfindent import h5out, impact_sweeps, plots  # noqa: E402
from surfindent.grid import PAPER_OV, PAPER_RS  # noqa: E402

RESULTS = os.path.join(REPO, "data", "results", "impact")
SUMMARY = os.path.join(RESULTS, "impact_summary.h5")
CURVE_POINTS = 2000
COLUMNS = ("sweep", "name", "rs_mm", "ov", "velocity", "hardness_GPa", "elastic", "plane", "I_V_mm3",
           "I_V_theory_mm3", "deviation_percent", "max_force_N", "max_displacement_mm", "spheres", "steps",
           "dt_s", "wall_s")


def _decode(value):
    """An attribute as h5out wrote it: JSON text for None, dicts and mixed lists."""
    if isinstance(value, str):
        try:
            return json.loads(value)
        except ValueError:
            return value
    return value


def read_run(path):
    """Scalars and thinned curves of one run file."""
    with h5py.File(path, "r") as f:
        inputs = {k: _decode(v) for k, v in f["inputs"].attrs.items()}
        disp, force = f["displacement"][()], f["force"][()]
        keep = np.unique(np.linspace(0, len(disp) - 1, min(len(disp), CURVE_POINTS)).astype(int))
        iv = float(f["indentation_volume"][-1])
        row = dict(rs_mm=inputs["rs"] * 1e3, ov=inputs["ov"], velocity=inputs["velocity"],
                   hardness_GPa=inputs["hardness"] / 1e9, elastic=bool(inputs["elastic"]),
                   plane=bool(inputs["plane"]), I_V_mm3=iv * 1e9, max_force_N=float(force.max()),
                   max_displacement_mm=float(disp.max()) * 1e3, spheres=int(f.attrs["n_spheres"]),
                   steps=int(f.attrs["steps"]), dt_s=float(f.attrs["dt"]), wall_s=float(f.attrs["wall_time_s"]))
        plastic = not (row["elastic"] or row["plane"])
        row["I_V_theory_mm3"] = inputs["theory_volume"] * 1e9 if plastic else float("nan")
        row["deviation_percent"] = (iv * 1e9 / row["I_V_theory_mm3"] - 1) * 100 if plastic else float("nan")
        versions = dict(f["versions"].attrs)
    return row, dict(displacement=disp[keep], force=force[keep]), versions


def summarize(runs_dir):
    """Summary of the run files, merged into the existing summary (a run file replaces the
    summary's row of the same name), so that a sweep continued later, e.g. on the finest
    grids only, adds to what was summarized before."""
    rows, curves, versions = [], {}, None
    if os.path.exists(SUMMARY):
        old_rows, old_curves = load_summary()
        rows = old_rows
        curves = {f"{sw}/{name}": dict(displacement=d, force=f) for (sw, name), (d, f) in old_curves.items()}
        with h5py.File(SUMMARY, "r") as f:
            versions = json.loads(f.attrs["runs_versions"])
    for sweep in impact_sweeps.SWEEPS:
        for path in sorted(glob.glob(os.path.join(runs_dir, sweep, "*.h5"))):
            if not h5out.is_complete(path):
                continue
            row, curve, versions = read_run(path)
            row.update(sweep=sweep, name=os.path.basename(path)[:-3])
            rows = [r for r in rows if (r["sweep"], r["name"]) != (sweep, row["name"])] + [row]
            curves[f"{sweep}/{row['name']}"] = curve
    if not rows:
        sys.exit(f"impact_figures: no complete run files under {runs_dir}: run scripts/impact_sweep.py first")
    rows.sort(key=lambda r: (r["sweep"], r["name"]))
    os.makedirs(RESULTS, exist_ok=True)
    groups = {key: curve for key, curve in curves.items()}
    table = {c: np.array([r[c] for r in rows]) for c in COLUMNS if c not in ("sweep", "name")}
    table["sweep"] = np.array([r["sweep"] for r in rows], dtype="S8")
    table["name"] = np.array([r["name"] for r in rows], dtype="S40")
    h5out.write_results(SUMMARY, table, inputs=dict(source=os.path.relpath(runs_dir, REPO),
                                                    sweeps=json.dumps(impact_sweeps.SWEEPS)),
                        groups={"curves/" + k: v for k, v in groups.items()},
                        scalars={"runs_versions": json.dumps(versions)})
    with open(os.path.join(RESULTS, "impact_runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k in COLUMNS})
    write_deviation_table(rows)
    print(f"{len(rows)} runs summarized into {SUMMARY}, impact_runs.csv and deviation_table.csv")


DEVIATION_AT_MM3 = (5.0, 20.0, 40.0)


def write_deviation_table(rows):
    """Per grid: I_V / eq. 10 - 1 [%] at eq. 10 volumes of 5, 20 and 40 mm³, interpolated
    linearly in the eq. 10 volume between the runs of fig6a (V varied) and, separately,
    fig6b (H varied); empty where the runs do not bracket the volume."""
    out = []
    for sweep in ("fig6a", "fig6b"):
        grids = sorted({(r["rs_mm"], r["ov"]) for r in rows if r["sweep"] == sweep})
        for rs, ov in grids:
            pts = sorted((r["I_V_theory_mm3"], r["deviation_percent"]) for r in rows
                         if r["sweep"] == sweep and r["rs_mm"] == rs and r["ov"] == ov)
            th, dev = np.array(pts).T
            row = {"sweep": sweep, "rs_mm": rs, "ov": ov}
            for v in DEVIATION_AT_MM3:
                row[f"dev_at_{v:g}mm3_percent"] = f"{np.interp(v, th, dev):.2f}" if th.min() <= v <= th.max() else ""
            out.append(row)
    with open(os.path.join(RESULTS, "deviation_table.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0]) if out else ["sweep"])
        w.writeheader()
        w.writerows(out)


def load_summary():
    if not os.path.exists(SUMMARY):
        sys.exit(f"impact_figures: {SUMMARY} missing: run 'impact_figures.py summarize' first")
    with h5py.File(SUMMARY, "r") as f:
        n = len(f["name"])
        rows = [{c: (f[c][i].decode() if f[c].dtype.kind == "S" else f[c][i].item()) for c in COLUMNS}
                for i in range(n)]
        curves = {}
        for r in rows:
            key = f"curves/{r['sweep']}/{r['name']}"
            if key in f:
                curves[(r["sweep"], r["name"])] = (f[key]["displacement"][()], f[key]["force"][()])
    return rows, curves


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("what", choices=("summarize", "fig5", "fig6a", "fig6b", "all"))
    ap.add_argument("--runs-dir", default=os.path.join(REPO, "out", "impact"))
    args = ap.parse_args(argv)
    if args.what == "summarize":
        return summarize(args.runs_dir)
    rows, curves = load_summary()
    for fig in (("fig5", "fig6a", "fig6b") if args.what == "all" else (args.what,)):
        path = os.path.join(RESULTS, f"{fig}.png")
        if fig == "fig5":
            plots.impact_fig5(rows, curves, PAPER_RS, PAPER_OV, path)
        else:
            x = "velocity" if fig == "fig6a" else "hardness_GPa"
            plots.impact_fig6(rows, fig, x, PAPER_RS, PAPER_OV, path)
        print(f"wrote {path}")


if __name__ == "__main__":
    main(sys.argv[1:])
