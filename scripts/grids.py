"""Properties of the 12 surface grids of the paper (its Fig. 4) on a 1 cm x 1 cm plate.

Prints a table (rs [mm], ov, N, a_s [mm^2], hd [mm], phi [deg]), writes it as CSV and draws
N, a_s and hd versus rs, one line per ov. Needs numpy and matplotlib only.

    yade -n -x scripts/grids.py [--out-dir DIR]
    /usr/bin/python3 scripts/grids.py [--out-dir DIR]

Defaults write <repo>/data/results/grids.csv and grids_fig4.png.
"""
import argparse
import csv
import inspect
import os
import sys

# Under `yade -x`, __file__ is /usr/bin/yade; the code object's filename is this script.
_HERE = os.path.dirname(os.path.abspath(inspect.getsourcefile(lambda: 0) or sys.argv[0]))
REPO = os.path.dirname(_HERE)
sys.path.insert(0, os.path.join(REPO, "src"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from surfindent import grid  # noqa: E402

PLATE = 1e-2  # plate length and width [m]
COLUMNS = ("rs_mm", "ov", "N", "a_s_mm2", "hd_mm", "phi_deg")


def table(size=PLATE):
    """One row (dict, mm units) per grid, for a size x size plate [m]."""
    rows = []
    for rs, ov in grid.PAPER_GRIDS:
        p = grid.grid_properties(grid.GridSpec(rs=rs, ov=ov, L=size, W=size))
        rows.append(dict(rs_mm=round(rs * 1e3, 6), ov=ov, N=p.N, a_s_mm2=p.a_s * 1e6, hd_mm=p.hd * 1e3,
                         phi_deg=p.phi_deg))
    return rows


def print_table(rows, out=sys.stdout):
    print(f"{'rs [mm]':>8} {'ov':>4} {'N':>7} {'a_s [mm^2]':>11} {'hd [mm]':>9} "
          f"{'phi [deg]':>9}", file=out)
    for r in rows:
        print(f"{r['rs_mm']:8.2f} {r['ov']:4.1f} {r['N']:7d} {r['a_s_mm2']:11.6f} "
              f"{r['hd_mm']:9.5f} {r['phi_deg']:9.2f}", file=out)


def write_csv(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in r.items()})


def plot(rows, path, size=PLATE):
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), constrained_layout=True)
    panels = (("N", "number of spheres N [-]"), ("a_s_mm2", "area per sphere $a_s$ [mm$^2$]"),
              ("hd_mm", "valley depth $h_d$ [mm]"))
    for ax, (key, label) in zip(axes, panels):
        for ov, marker in zip(grid.PAPER_OV, "osD"):
            sel = [r for r in rows if r["ov"] == ov]
            ax.plot([r["rs_mm"] for r in sel], [r[key] for r in sel], marker=marker,
                    label=f"ov = {ov:g}")
        ax.set_xlabel("sphere radius $r_s$ [mm]")
        ax.set_ylabel(label)
        ax.set_xticks([rs * 1e3 for rs in grid.PAPER_RS])
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_yscale("log")
    axes[0].legend()
    fig.suptitle(f"Surface grids on a {size * 1e3:g} mm x {size * 1e3:g} mm plate")
    fig.savefig(path, dpi=150)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", default=os.path.join(REPO, "data", "results"),
                    help="folder for grids.csv and grids_fig4.png (default: %(default)s)")
    args = ap.parse_args(argv)
    os.makedirs(args.out_dir, exist_ok=True)
    rows = table()
    print_table(rows)
    csv_path = os.path.join(args.out_dir, "grids.csv")
    png_path = os.path.join(args.out_dir, "grids_fig4.png")
    write_csv(rows, csv_path)
    plot(rows, png_path)
    print(f"wrote {csv_path}\nwrote {png_path}")


if __name__ == "__main__":
    main()
