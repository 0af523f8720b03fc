"""The look of every figure: type readable when three panels share a slide, one way to save, and the shared helpers
for many curves: distinct colours, labels without what all runs share, a legend under the axes.

Figures are matplotlib ``Figure`` objects drawn without pyplot. Text takes its size from matplotlib's rcParams when
it is created, so every figure module calls :func:`use` at import; sizes are then set here only (13 pt text, 12 pt
ticks, 11 pt legends at 150 dpi). A legend never lies over the data: figures with more than a few curves put it
under the axes (:func:`legend_below`)."""
import os
import textwrap

import matplotlib

FONTS = {"font.size": 13, "axes.titlesize": 13, "axes.labelsize": 13, "xtick.labelsize": 12,
         "ytick.labelsize": 12, "legend.fontsize": 11, "figure.titlesize": 15, "lines.linewidth": 1.6,
         "axes.xmargin": 0.03, "axes.ymargin": 0.06}
DPI = 150

#: Colours told apart at a glance: matplotlib's ten, then black and gold.
PALETTE = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:gray",
           "tab:olive", "tab:cyan", "black", "gold")
LINE_STYLES = ("-", "--", ":", "-.")
MARKERS = "os^DvP*X"


def use() -> None:
    """Set the project's font sizes and line widths in matplotlib's rcParams."""
    matplotlib.rcParams.update(FONTS)


def suptitle(fig: "matplotlib.figure.Figure", text: str) -> None:
    """A figure's title, broken into lines that fit its width (a long one was cut off at both ends): at most as many
    characters a line as the width holds at 0.6 em a character of the title's size."""
    size = matplotlib.rcParams["figure.titlesize"]
    size = size if isinstance(size, (int, float)) else matplotlib.font_manager.FontProperties(size=size).get_size()
    width = int(fig.get_figwidth() * 72 / (0.6 * size))
    fig.suptitle(textwrap.fill(text, width=max(width, 20), break_long_words=False))


def save(fig: "matplotlib.figure.Figure", path: str, layout: bool = True) -> None:
    """Lay out (``layout``: ``tight_layout``; False: the caller laid it out, e.g. :func:`legend_below`) and write a
    figure as a PNG, making its folder."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    if layout:
        fig.tight_layout()
    fig.savefig(path, dpi=DPI)


def curve_styles(n: int) -> list:
    """Styles of ``n`` curves or point sets, no two alike: dicts of ``color``, ``ls`` and ``marker``. The first
    len(:data:`PALETTE`) differ in colour (solid, round markers); the next ones take the colours again, dashed, with
    square markers, and so on."""
    k = len(PALETTE)
    return [dict(color=PALETTE[i % k], ls=LINE_STYLES[(i // k) % len(LINE_STYLES)],
                 marker=MARKERS[(i // k) % len(MARKERS)]) for i in range(n)]


def ov_colours(ov_values) -> dict:
    """One colour per grid ov (ov -> colour), the same in every figure whatever grids it holds: the paper's ov (1.5,
    2, 3) take the first colours of :data:`PALETTE`, other values the next ones in increasing order, so that two
    figures agree even when one of them lacks a grid.

    Parameters
    ----------
    ov_values : iterable of float
        The grids' ov [-]."""
    from ..models.grid import PAPER_OV
    order = list(PAPER_OV) + sorted(set(ov_values) - set(PAPER_OV))
    return {ov: PALETTE[order.index(ov) % len(PALETTE)] for ov in ov_values}


def split_common(parts: list) -> tuple:
    """What a set of runs shares, and what tells each apart: ``parts`` holds one list of label parts (str) per run;
    returns ``(common, labels)``, ``common`` the parts every run has (in the first run's order), ``labels`` one str per
    run of its other parts joined by ", " ("" where a run has none)."""
    common = [p for p in parts[0] if all(p in q for q in parts)] if parts else []
    return common, [", ".join(p for p in q if p not in common) for q in parts]


def handles_of(axes) -> tuple:
    """The legend entries of several axes, each label once, in order: ``(handles, labels)`` for :func:`legend_below`.

    Parameters
    ----------
    axes : iterable of matplotlib Axes"""
    seen = {}
    for ax in axes:
        for h, text in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(text, h)
    return list(seen.values()), list(seen)


def legend_below(fig: "matplotlib.figure.Figure", handles: list, labels: list, max_columns: int = 4) -> None:
    """A legend for the whole figure under its axes, in as many columns (at most ``max_columns``) as fit its width:
    the figure grows by the legend's height, the axes are laid out above it (save with ``layout=False``)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    renderer = FigureCanvasAgg(fig).get_renderer()
    for ncol in range(max(1, min(max_columns, len(labels))), 0, -1):
        legend = fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize="small", frameon=False)
        box = legend.get_window_extent(renderer)
        if box.width <= 0.98 * fig.bbox.width or ncol == 1:
            break
        legend.remove()
    height = box.height / fig.dpi + 0.1            # inches
    fig.set_figheight(fig.get_figheight() + height)
    fig.tight_layout(rect=(0, height / fig.get_figheight(), 1, 1))
