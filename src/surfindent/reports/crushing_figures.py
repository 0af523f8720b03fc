"""The paper's Fig. 14 from crushing run files (cut, cluster, plates, overlaps, history), and the fragment sizes.

One row of four panels per run: a vertical cut (x-z) through the plates and the cluster at y = 0, the cluster seen
from above (coloured by height), and each plate seen from above coloured by plastic depth. A last row for all runs:
the overlap-ratio distributions (rigid against indentable plates), breakage events against the gap between the
plates (so runs at other approach speeds compare), and load and I_V against time. Axes in mm, µm, N, ms."""
from dataclasses import replace

import numpy as np
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..models import fragment_sizes
from ..models.inputs import off_default, specs
from ..scenarios.crushing_scene import CrushingInputs, inputs_from_dict
from . import smoke, style

style.use()

#: The inputs a sensitivity run changes (:func:`figure_groups`).
SENSITIVITY = ("load_factor", "approach_speed", "load_on", "plate_size", "sand_law", "split", "density_scaling", "seed")
DEFAULTS = CrushingInputs()


def label(run: dict) -> str:
    """Legend label of a run (a run file's content, :func:`~surfindent.io.readers.read_run`): sand, plates, wet or
    dry, and every other input off its default, as its declaration names it
    (:func:`~surfindent.models.inputs.off_default`)."""
    inp = inputs_from_dict(run["inputs"])
    plates = "rigid plates" if inp.plates == "rigid" else f"H = {inp.hardness / 1e9:g} GPa"
    own = ("sand", "plates", "hardness", "wet")
    extra = "".join(f", {w}" for w in off_default(inp, tuple(n for n in specs(inp) if n not in own)))
    return f"{inp.sand}, {plates}, {'wet' if inp.wet else 'dry'}{extra}"


def _is_variant(run: dict) -> bool:
    inp = inputs_from_dict(run["inputs"])
    return any(getattr(inp, k) != getattr(DEFAULTS, k) for k in SENSITIVITY)


def _same_but_sensitivity(a: dict, b: dict) -> bool:
    ia, ib = inputs_from_dict(a["inputs"]), inputs_from_dict(b["inputs"])
    return replace(ia, **{k: getattr(ib, k) for k in SENSITIVITY}) == ib


def figure_groups(runs: dict) -> dict:
    """The runs of each Fig. 14 by default, from ``runs`` (name -> run,
    :func:`~surfindent.io.readers.read_crushing_summary`): figure name (``"GB"``, ``"GB_sensitivity"``, …) -> runs in
    name order. A sand's figure holds its runs at the defaults of :data:`SENSITIVITY`; its sensitivity figure holds
    the runs that change any of them, each beside the default run they otherwise equal (inputs missing from older
    files count as their defaults). Sands without runs and sensitivity figures without variants are left out."""
    groups = {}
    ordered = [r for _, r in sorted(runs.items())]
    for sand in sorted({inputs_from_dict(r["inputs"]).sand for r in ordered}):
        own = [r for r in ordered if inputs_from_dict(r["inputs"]).sand == sand]
        base = [r for r in own if not _is_variant(r)]
        variants = [r for r in own if _is_variant(r)]
        if base:
            groups[sand] = base
        if variants:
            groups[f"{sand}_sensitivity"] = [r for r in own if _is_variant(r)
                                             or any(_same_but_sensitivity(r, v) for v in variants)]
    return groups


def _circles(ax, x, y, r, values=None, cmap="viridis", colour="0.6", vmin=None, vmax=None):
    patches = [Circle((a, b), c) for a, b, c in zip(x, y, r)]
    coll = PatchCollection(patches, cmap=cmap if values is not None else None, edgecolor="k", linewidth=0.2)
    if values is not None:
        coll.set_array(np.asarray(values))
        coll.set_clim(vmin, vmax)
    else:
        coll.set_facecolor(colour)
    ax.add_collection(coll)
    return coll


def _between_plates(run) -> tuple:
    """The z span between the plates' deepest points at the end [m]: from the bottom plate's
    free face less its largest plastic depth to the top plate's face plus its own (the
    fragments lie in the indents, also where the plates touch and the gap is about 0)."""
    return -float(run["bottom"]["depth"].max()), float(run["gap"][-1] + run["top"]["depth"].max())


def _cut(fig, ax, run):
    """Spheres cut by the plane y = 0, in x-z [mm], over the middle of the cluster: a window
    of x about three times the height shown (at one scale, the plates' 10 mm against a gap
    of 0.1 mm leave nothing to see)."""
    f = run["fragments"]
    rs = inputs_from_dict(run["inputs"]).rs
    for name, colour in (("bottom", "0.75"), ("top", "0.55")):
        g = run[name]
        sel = np.abs(g["y"]) < rs
        zc = -rs - g["depth"][sel] if name == "bottom" else run["gap"][-1] + rs + g["depth"][sel]
        r = np.sqrt(np.maximum(rs**2 - g["y"][sel]**2, 0))
        _circles(ax, g["x"][sel] * 1e3, zc * 1e3, r * 1e3, colour=colour)
    pos, rad = f["position"], f["radius"]
    sel = np.abs(pos[:, 1]) < rad
    r = np.sqrt(np.maximum(rad[sel]**2 - pos[sel, 1]**2, 0))
    _circles(ax, pos[sel, 0] * 1e3, pos[sel, 2] * 1e3, r * 1e3, colour="tab:orange")
    low, high = _between_plates(run)
    low, high = low - 2 * rs, high + 2 * rs
    half = min(1.5 * (high - low), 0.6 * inputs_from_dict(run["inputs"]).plate_side)
    ax.set_xlim(-half * 1e3, half * 1e3)
    ax.set_ylim(low * 1e3, high * 1e3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title("cut at y = 0 (the middle): plates (grey), fragments", fontsize="medium")


def _cluster(fig, ax, run):
    f = run["fragments"]
    pos, rad = f["position"], f["radius"]
    order = np.argsort(pos[:, 2])
    # colours span the space between the plates' deepest points: a fragment that left them
    # (dropped off an edge) would stretch the scale to its fall
    low, high = _between_plates(run)
    coll = _circles(ax, pos[order, 0] * 1e3, pos[order, 1] * 1e3, rad[order] * 1e3, values=pos[order, 2] * 1e3,
                    vmin=low * 1e3, vmax=max(high, low + 1e-12) * 1e3)
    fig.colorbar(coll, ax=ax, label="height z [mm] (0: bottom plate's face)")
    half = 0.5 * inputs_from_dict(run["inputs"]).plate_side * 1e3
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    s = run["scalars"]
    # an agglomerate's fragments are clusters of its spheres: the panel draws the spheres
    drawn = f"{len(rad)} spheres of {s['fragments']} fragments" if "fragment" in f else f"{s['fragments']} fragments"
    ax.set_title(f"{drawn} from above\ncluster {s['cluster_length'] * 1e3:.2f} mm long", fontsize="medium")


def _plate(fig, ax, run, name, vmax):
    g = run[name]
    sc = ax.scatter(g["x"] * 1e3, g["y"] * 1e3, c=g["depth"] * 1e6, s=6, cmap="magma_r", vmin=0, vmax=vmax)
    fig.colorbar(sc, ax=ax, label="plastic depth [µm]")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"{name} plate: max {g['depth'].max() * 1e6:.1f} µm", fontsize="medium")


def _history(last, runs):
    """The last row: overlap ratios, breakage events against the gap, load and I_V against time, of all runs, run i in
    colour Ci (given per run, not taken from each panel's cycle: a run without contacts draws no histogram, which
    shifted the later runs' colours there against the legend)."""
    for i, run in enumerate(runs):
        colour = f"C{i % 10}"
        ratios = run["overlap"]["ratio"]
        if len(ratios):
            rigid = inputs_from_dict(run["inputs"]).plates == "rigid"
            last[0].hist(ratios, bins=np.linspace(0, max(0.3, ratios.max()), 40), histtype="step", density=True,
                         ls="-" if rigid else "--", color=colour, label=label(run))
        t = run["time"] * 1e3
        last[1].plot(run["gap"] * 1e3, run["n_breaks"], color=colour, label=label(run))
        last[2].plot(t, run["load_top"] / 1e3, color=colour, label=label(run))
        last[2].axhline(inputs_from_dict(run["inputs"]).target_force / 1e3, color=colour, ls=":", lw=1, zorder=3)
        last[3].plot(t, run["iv_bottom"] * 1e9, color=colour, label=label(run))
    last[0].set_xlabel("overlap / smaller radius [-] (solid: rigid plates)")
    last[0].set_ylabel("probability density")
    last[1].set_ylabel("breakage events")
    last[2].set_ylabel("load on the top plate [kN] (dotted: target)")
    last[3].set_ylabel("$I_V$ of the bottom plate [mm³]")
    last[1].set_xlabel("gap between the plates [mm] (closing to the right)")
    last[1].invert_xaxis()
    for a in last[2:]:
        a.set_xlabel("time [ms]")
    for a in last:
        a.grid(alpha=0.3)


def fig14(runs: list, png_path: str) -> None:
    """Fig. 14 of a set of crushing runs (run files' contents: :func:`~surfindent.io.readers.read_run`, or the runs of
    :func:`~surfindent.io.readers.read_crushing_summary`), saved as a PNG; its title says so when a run is of the small
    preset, a smoke test (:mod:`~surfindent.reports.smoke`)."""
    height = 4.2 * (len(runs) + 1)  # inches
    fig = Figure(figsize=(19, height))
    axes = fig.subplots(len(runs) + 1, 4, squeeze=False)
    vmax = max(max(float(r["bottom"]["depth"].max()), float(r["top"]["depth"].max())) for r in runs) * 1e6 or 1.0
    for row, run in zip(axes, runs):
        _cut(fig, row[0], run)
        row[0].set_title(f"{label(run)}\n{row[0].get_title()}", fontsize="medium")
        _cluster(fig, row[1], run)
        _plate(fig, row[2], run, "bottom", vmax)
        _plate(fig, row[3], run, "top", vmax)
    _history(axes[-1], runs)
    # one legend under the row: in each panel it covered the curves
    handles, labels = axes[-1][1].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(runs), 4), fontsize="medium")
    style.suptitle(fig, "Fig. 14: a sand grain crushed between two steel plates"
                   + smoke.title_suffix(inputs_from_dict(r["inputs"]).preset for r in runs))
    fig.tight_layout(rect=(0, 0.5 / height, 1, 1))  # 0.5 inch for the legend
    style.save(fig, png_path, layout=False)


def psd_runs(groups: dict) -> list:
    """The runs of the size-distribution figure, from ``groups`` (figure name -> runs: :func:`figure_groups`, or one
    group of named runs): every run of the main figures, and the sensitivity runs that change the fragment pattern
    (what the figure compares), once each."""
    chosen = [r for name, group in groups.items() if not name.endswith("_sensitivity") for r in group]
    chosen += [r for name, group in groups.items() if name.endswith("_sensitivity") for r in group
               if inputs_from_dict(r["inputs"]).split != DEFAULTS.split
               and all(r is not c for c in chosen)]
    return chosen


def psd_figure(runs: list, psd: tuple, png_path: str) -> list:
    """The fragments' size distributions by mass of ``runs`` (run files' contents: their ``fragments/radius``, and
    ``fragments/fragment`` where the fragments are clusters of spheres: an agglomerate's)
    against the binned reference ``psd`` = ``(d_min, d_max, mass_fraction)`` [m, m, -] (the compression sample's,
    ``data/sand_fragments_psd.csv``, :func:`surfindent.samples.size_distribution.read_psd`), saved as a PNG. Returns,
    per run, :func:`surfindent.models.fragment_sizes.compare` (counts, d10/d50/d90)."""
    fig = Figure(figsize=(8, 5.5))
    ax = fig.subplots()
    edges, passing = fragment_sizes.binned_passing(*psd)
    ax.plot(edges * 1e6, passing * 100, color="k", lw=2, label="compression sample (data/sand_fragments_psd.csv)")
    compared = []
    for i, run in enumerate(runs):
        d = fragment_sizes.fragment_diameters(run["fragments"]["radius"], run["fragments"].get("fragment"))
        sizes, share = fragment_sizes.mass_passing(d)
        c = fragment_sizes.compare(d, *psd)
        compared.append(c)
        ax.step(sizes * 1e6, share * 100, where="post", color=f"C{i % 10}",
                label=f"{label(run)}: {c['fragments']} fragments, d50 {c['d'][50] * 1e6:.0f} µm")
    ax.set_xscale("log")
    ax.set_xlabel("fragment diameter [µm]")
    ax.set_ylabel("mass finer [%]")
    ax.set_ylim(0, 100)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize="small", loc="lower right")
    ax.set_title("Fragment sizes by mass after crushing")
    style.save(fig, png_path)
    return compared
