"""Figures of shearing runs: the traction against the slip, and the steady traction against the load shares.

Axes in mm and dimensionless traction (tangential over normal load of the top plate). Each run keeps one colour (and
line style or marker) in both figures; what all runs share is said once, in the title, and the legend, under the
axes, names what tells them apart. A title says so when a run starts from the small crushing preset, a smoke test.
"""
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..scenarios.crushing_scene import CrushingInputs
from ..scenarios.shearing import ShearInputs, inputs_from_flat, steady_start
from . import smoke, style
from .shear_summary import grid_period

DEFAULT_SLIP_SPEED = ShearInputs.slip_speed       # [m/s]
DEFAULT_SEED = CrushingInputs.seed
REFERENCE_DASHES = ("--", ":", "-", "-.")     # the contacts' own friction: one per pair

style.use()


def label_parts(run: dict) -> list:
    """What names a shearing run (a run file's content, :func:`~surfindent.io.readers.read_run`), part by part (str):
    sand (or unsanded), plates, wet or dry, rule, friction, the rolling resistance where there is one (or free rolling
    where the shearing takes the crushing's away), the slip speed and the crushing's seed where they are not the
    defaults."""
    inp = inputs_from_flat(run["inputs"])
    c = inp.crushing
    parts = [c.sand if inp.sanded else "unsanded", "rigid" if c.plates == "rigid" else f"H = {c.hardness / 1e9:g} GPa",
             "wet" if c.wet else "dry", inp.rule, f"mu sand-steel {inp.mu_sand_steel:g}",
             f"steel-steel {inp.steel_friction:g}"]
    if inp.rolling_resistance:
        parts.append(f"rolling eta {inp.rolling_resistance:g}")
    if inp.free_rolling:
        parts.append("free rolling")
    if inp.slip_speed != DEFAULT_SLIP_SPEED:
        parts.append(f"{inp.slip_speed:g} m/s")
    if c.seed != DEFAULT_SEED:
        parts.append(f"crushing seed {c.seed}")
    return parts


def label(run: dict) -> str:
    """The legend label of a shearing run: its :func:`label_parts` joined."""
    return ", ".join(label_parts(run))


def _finish(fig, runs: list, title: str, handles: list, extra: list = ()) -> None:
    """Title ``title`` with what all ``runs`` share (and the smoke-test note), and the legend under the axes: one entry
    per run (``handles``) with what tells it apart, then ``extra`` (handles with their own labels)."""
    common, labels = style.split_common([label_parts(r) for r in runs])
    presets = [inputs_from_flat(r["inputs"]).crushing.preset for r in runs]
    style.suptitle(fig, title + (f": {', '.join(common)}" if common else "") + smoke.title_suffix(presets))
    entries = [(h, text) for h, text in zip(handles, labels) if text] + [(h, h.get_label()) for h in extra]
    style.legend_below(fig, [h for h, _ in entries], [text for _, text in entries], max_columns=2)


def traction_figure(runs: list, png_path: str) -> None:
    """Traction and the sand-steel share of the normal load against the slip, one curve per run (run files' contents),
    saved as a PNG. Each run's steady traction (the file's ``traction_steady``) is drawn as a thick line over its
    averaging window (whole grid periods in the last half of the slip, :func:`~surfindent.scenarios.shearing.
    steady_start`), the window shaded: the grid's sawtooth swings far wider than the value quoted."""
    fig = Figure(figsize=(13, 5.2))
    ax_t, ax_s = fig.subplots(1, 2)
    handles, windows = [], set()
    for run, look in zip(runs, style.curve_styles(len(runs))):
        slip = run["slip"] * 1e3
        ax_t.plot(slip, run["traction"], color=look["color"], ls=look["ls"], lw=0.9, alpha=0.55)
        start = steady_start(float(run["slip"][-1]), grid_period(run)) * 1e3
        windows.add((round(start, 9), round(float(slip[-1]), 9)))
        ax_t.plot([start, slip[-1]], [run["scalars"]["traction_steady"]] * 2, color=look["color"], lw=3.5,
                  solid_capstyle="butt", zorder=4)
        n = np.asarray(run["normal_load"], dtype=float)
        share = np.divide(run["normal_sand_steel"], n, out=np.full_like(n, np.nan), where=n != 0)
        ax_s.plot(slip, share, color=look["color"], ls=look["ls"], lw=1.2)
        handles.append(Line2D([], [], color=look["color"], ls=look["ls"], lw=2))
    for a, b in sorted(windows):
        ax_t.axvspan(a, b, color="0.88", lw=0, zorder=0)
    ax_t.set(xlabel="slip [mm]", ylabel="traction F_t / F_n [-]", title="traction coefficient")
    ax_s.set(xlabel="slip [mm]", ylabel="share [-]", ylim=(-0.02, 1.02),
             title="normal load through sand-steel contacts")
    extra = [Patch(color="0.88", label="averaging window: whole grid periods in the last half of the slip"),
             Line2D([], [], color="0.3", lw=3.5, label="steady traction: the mean over the window (thick)")]
    _finish(fig, runs, "Shearing the crushed sand", handles, extra)
    style.save(fig, png_path, layout=False)


def share_figure(runs: list, png_path: str) -> None:
    """Steady traction against the sand-steel share of the normal load, one point per run (in its colour of
    :func:`traction_figure`), beside the line each pair of contact frictions gives when every contact slides at its
    own (mu_steel + share x (mu_sand_steel - mu_steel)), one line style per pair; saved as a PNG."""
    fig = Figure(figsize=(9, 6))
    ax = fig.subplots()
    share = np.array([0.0, 1.0])
    inputs = [inputs_from_flat(r["inputs"]) for r in runs]
    references = []
    for k, (steel, sand) in enumerate(sorted({(inp.steel_friction, inp.mu_sand_steel) for inp in inputs})):
        line, = ax.plot(share, steel + share * (sand - steel), ls=REFERENCE_DASHES[k % len(REFERENCE_DASHES)],
                        color="0.25", lw=1.3, label=f"every contact at its own friction: steel-steel {steel:g}, "
                                                    f"sand-steel {sand:g}")
        references.append(line)
    handles = []
    for run, look in zip(runs, style.curve_styles(len(runs))):
        s = run["scalars"]
        handles.append(ax.plot(s["sand_steel_normal_share"], s["traction_steady"], ls="none", marker=look["marker"],
                               color=look["color"], ms=8, mec="k", mew=0.5)[0])
    ax.set(xlabel="sand-steel share of the normal load [-]", ylabel="steady traction [-]", xlim=(-0.02, 1.02))
    ax.grid(alpha=0.3)
    _finish(fig, runs, "Steady traction against the sand-steel share", handles, references)
    style.save(fig, png_path, layout=False)
