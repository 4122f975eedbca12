"""Shared figure helpers: one look for every study, PNG and PDF side by side.

Study modules draw with matplotlib's object API on the Agg backend and hand
the figure to :func:`save_figure`, which writes ``<stem>.png`` and
``<stem>.pdf`` atomically (nothing half-written is left behind).
"""

from __future__ import annotations

from pathlib import Path

from rftcore.model.units import DEG
from rftcore.output.files import atomic_path

RAD_TO_DEG = 1.0 / DEG
#: Every figure is written in each of these formats.
FIGURE_FORMATS = ("png", "pdf")
STYLE = {
    "figure.dpi": 110,
    "savefig.dpi": 150,
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "image.cmap": "viridis",
}


def _pyplot():
    """matplotlib.pyplot on the Agg backend, imported on first use (it costs every workflow job ~0.5 s otherwise)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def new_figure(nrows=1, ncols=1, width=6.4, height=4.2, **kwargs):
    """A figure and its axes in the house style."""
    plt = _pyplot()
    with plt.rc_context(STYLE):
        kwargs.setdefault("layout", "constrained")  # colour bars and labels never overlap
        fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), squeeze=False, **kwargs)
    return fig, axes


def save_figure(fig, stem) -> list[Path]:
    """Write ``stem``.png and ``stem``.pdf (``stem`` may carry either suffix); close the figure.

    The layout and the tight bounding box are found once, at the PNG's dpi, and every format reuses them:
    ``bbox_inches="tight"`` per format drew each figure twice for each file (the length study: 9.2 -> 6.6 s).
    The layout engine runs by itself, not inside a draw that renders nothing (length study's figures: a further
    0.88x); the PNG is that of ``savefig(bbox_inches="tight")``, pixel for pixel (tests/test_figures.py).
    """
    stem = Path(stem)
    if stem.suffix[1:] in FIGURE_FORMATS:
        stem = stem.with_suffix("")
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    plt = _pyplot()
    with plt.rc_context(STYLE):
        fig.set_dpi(STYLE["savefig.dpi"])
        engine = fig.get_layout_engine()
        if engine is not None:  # the layout alone: a whole draw only to run it cost ~0.5 s a study
            engine.execute(fig)
        # None, not "none": a placeholder engine would still make every savefig draw the figure once more.
        fig.set_layout_engine(None)
        pad = plt.rcParams["savefig.pad_inches"]
        bbox = fig.get_tightbbox(fig.canvas.get_renderer()).padded(pad)
        for fmt in FIGURE_FORMATS:
            path = stem.with_suffix(f".{fmt}")
            with atomic_path(path) as tmp:
                fig.savefig(tmp, format=fmt, bbox_inches=bbox)
            paths.append(path)
    plt.close(fig)
    return paths


def figure_files(*stems) -> list[str]:
    """The file names :func:`save_figure` writes for these stems (for a study's ``products``)."""
    return [f"{stem}.{fmt}" for stem in stems for fmt in FIGURE_FORMATS]
