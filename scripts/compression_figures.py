"""Figures and summaries of the granular compression runs (paper Figs. 9 and 10).

    python3 scripts/compression_figures.py summarize [--runs-dir DIR] [--preset small|full|full-tiled] [--out-dir DIR]
    python3 scripts/compression_figures.py fig9|fig10|all [--out-dir DIR] [--preset small|full|full-tiled]

summarize: reads the run files (DIR/<sand>_<preset>_*.h5), writes into --out-dir
(default data/results/compression) compression_<preset>_summary.h5 (per run: curves thinned
to <= 600 points, final and intermediate histograms, inputs, versions) and
compression_<preset>_runs.csv (final force and I_V, peak and mean of the contacts-per-sphere
histogram, wall time).
Runs already in an existing summary are kept, so a summary grows as runs arrive.
fig9 / fig10: the paper's figures from the summary (elastic + plane; plastic).
"""
import argparse
import csv
import inspect
import json
import os
import sys

import numpy as np

_HERE = os.path.dirname(os.path.abspath(inspect.getsourcefile(lambda: 0) or sys.argv[0]))
REPO = os.path.dirname(_HERE)
sys.path.insert(0, os.path.join(REPO, "src"))

from surfindent import granular_stats, h5out, plots_compression  # noqa: E402

CURVES = ("path", "force", "floor_force", "indentation_volume", "yield_area", "inertial_number", "dt", "time")


def thin(n, keep=600):
    return np.unique(np.r_[np.linspace(0, n - 1, min(n, keep)).astype(int), n - 1])


def read_summary(path):
    import h5py
    runs = {}
    if not os.path.exists(path):
        return runs
    with h5py.File(path, "r") as f:
        for name, g in f["runs"].items():
            run = {k: g[k][()] for k in CURVES}
            run["snapshots"] = {k: v[()] for k, v in g["snapshots"].items()}
            run["inputs"] = json.loads(g.attrs["inputs"])
            run["scalars"] = json.loads(g.attrs["scalars"])
            runs[name] = run
    return runs


def summarize(runs_dir, preset, out_dir):
    import h5py
    path = os.path.join(out_dir, f"compression_{preset}_summary.h5")
    runs = read_summary(path)
    for fname in sorted(os.listdir(runs_dir)) if os.path.isdir(runs_dir) else []:
        full = os.path.join(runs_dir, fname)
        if not (fname.endswith(".h5") and f"_{preset}_" in fname and h5out.is_complete(full)):
            continue
        r = plots_compression.read_run(full)
        idx = thin(len(r["path"]))
        run = {k: r[k][idx] for k in CURVES}
        run["snapshots"] = r["snapshots"]
        run["inputs"] = {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in r["inputs"].items()}
        run["scalars"] = {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in r["scalars"].items()}
        with h5py.File(full, "r") as f:
            run["scalars"]["versions"] = {k: str(v) for k, v in f["versions"].attrs.items()}
        runs[fname[:-3]] = run
    if not runs:
        raise SystemExit(f"no complete {preset} runs in {runs_dir}")
    os.makedirs(out_dir, exist_ok=True)
    tmp = path + ".tmp"
    with h5py.File(tmp, "w") as f:
        g = f.create_group("runs")
        for name, run in sorted(runs.items()):
            rg = g.create_group(name)
            for k in CURVES:
                rg.create_dataset(k, data=run[k])
            sg = rg.create_group("snapshots")
            for k, v in run["snapshots"].items():
                sg.create_dataset(k, data=v)
            rg.attrs["inputs"] = json.dumps(run["inputs"], default=str)
            rg.attrs["scalars"] = json.dumps(run["scalars"], default=str)
        f.attrs["units"] = "SI: m, N, m^3, m^2, s"
        f.attrs["versions"] = json.dumps(h5out.versions())
    os.replace(tmp, path)
    rows = []
    for name, run in sorted(runs.items()):
        inp, snaps, sc = run["inputs"], run["snapshots"], run["scalars"]
        rows.append(dict(run=name, mode=inp["mode"], rs_mm=inp["rs"] * 1e3 if inp["mode"] != "plane" else "",
                         ov=inp["ov"] if inp["mode"] != "plane" else "",
                         hardness_GPa=inp["hardness"] / 1e9 if inp["mode"] == "plastic" else "",
                         n_grains=inp["n_grains"], final_path_mm=f"{run['path'][-1] * 1e3:.5f}",
                         final_force_N=f"{run['force'][-1]:.6g}",
                         final_IV_mm3=f"{run['indentation_volume'][-1] * 1e9:.6g}",
                         contacts_peak=granular_stats.histogram_peak(snaps["contacts_hist"][-1])
                         if inp["mode"] != "plane" else "",
                         contacts_mean=f"{granular_stats.histogram_mean(snaps['contacts_hist'][-1]):.2f}"
                         if inp["mode"] != "plane" else "",
                         n_contacts=int(snaps["n_contacts"][-1]), steps=sc["steps"],
                         wall_time_s=f"{sc['wall_time_s']:.0f}"))
    with open(os.path.join(out_dir, f"compression_{preset}_runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"{len(runs)} runs in {path}")
    return runs


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("what", choices=("summarize", "fig9", "fig10", "all"))
    ap.add_argument("--runs-dir", default=os.path.join(REPO, "out", "compression"))
    ap.add_argument("--preset", default="small",
                    help="runs whose file name holds _<preset>_: small (default), full, full-tiled, ...")
    ap.add_argument("--out-dir", default=os.path.join(REPO, "data", "results", "compression"))
    args = ap.parse_args(argv)
    if args.what == "summarize":
        summarize(args.runs_dir, args.preset, args.out_dir)
        return 0
    runs = list(read_summary(os.path.join(args.out_dir, f"compression_{args.preset}_summary.h5")).values())
    if not runs:
        raise SystemExit("no summary: run `compression_figures.py summarize` first")
    for fig in (("fig9", "fig10") if args.what == "all" else (args.what,)):
        plastic = fig == "fig10"
        chosen = [r for r in runs if (r["inputs"]["mode"] == "plastic") == plastic]
        if not chosen:
            print(f"{fig}: no {'plastic' if plastic else 'elastic'} runs yet")
            continue
        out = os.path.join(args.out_dir, f"{fig}_{args.preset}.png")
        plots_compression.paper_figure(chosen, out, plastic)
        print(f"{fig}: {out} ({len(chosen)} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
