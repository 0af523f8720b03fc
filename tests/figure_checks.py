"""Checks of the project's figures shared by the tests: what a figure says and whether a reader can read it."""
from matplotlib.backends.backend_agg import FigureCanvasAgg


def keep_figures(monkeypatch):
    """The figures the reports save (``style.save``), kept in the list returned instead of written."""
    from surfindent.reports import style
    figures = []
    monkeypatch.setattr(style, "save", lambda fig, path, **kw: figures.append(fig))
    return figures


def title(fig) -> str:
    """A figure's title (its suptitle, else the first axes' title), its lines joined by spaces."""
    text = fig._suptitle.get_text() if fig._suptitle is not None else fig.axes[0].get_title()
    return " ".join(text.split("\n"))


def assert_title_inside(fig):
    """A figure's title lies whole inside the figure (a long one was cut off at both ends)."""
    fig.tight_layout()
    box = fig._suptitle.get_window_extent(FigureCanvasAgg(fig).get_renderer())
    assert box.x0 >= -0.5 and box.x1 <= fig.bbox.width + 0.5 and box.y1 <= fig.bbox.height + 0.5, \
        f"title {box} outside the figure {fig.bbox}"


def assert_legends_clear(fig):
    """No legend lies in an axes (they covered curves), and a figure's legends lie whole inside the figure (one was cut
    off at its right edge), clear of every axes."""
    renderer = FigureCanvasAgg(fig).get_renderer()
    inside = [ax.get_ylabel() or ax.get_title() for ax in fig.axes if ax.get_legend() is not None]
    assert not inside, f"legends in the axes {inside}"
    assert fig.legends, "no legend"
    for legend in fig.legends:
        box = legend.get_window_extent(renderer)
        assert box.x0 >= -0.5 and box.y0 >= -0.5 and box.x1 <= fig.bbox.width + 0.5 and \
            box.y1 <= fig.bbox.height + 0.5, f"legend {box} outside the figure {fig.bbox}"
        assert not any(box.overlaps(ax.get_window_extent(renderer)) for ax in fig.axes), "a legend over an axes"
