"""A user wheel's cube over the conditions (``rft sweep``, target ``wheel_sweeps``; docs/outlines.md): v and P
against the first swept condition, one line per value of the second (further ones at their first value)."""

from __future__ import annotations

import numpy as np

from rftcore.output.figures.style import new_figure, save_figure

PANELS = (("v_avg", "mean speed v (m/s)"), ("power_avg", "mean power P (W)"))


def wheel_sweep_figure(cube, stem, title=None):
    """Two panels (v, P) of a :func:`rftcore.api.cubes.condition_cube`; points that are not ok are gaps (NaN).
    Returns the files written (``stem``.png and .pdf)."""
    dims = list(cube["v_avg"].dims)
    x = dims[0]
    rest = {d: 0 for d in dims[2:]}
    lines = cube[dims[1]].values if len(dims) > 1 else [None]
    fig, axes = new_figure(1, len(PANELS), width=9.0, height=3.6)
    for ax, (name, label) in zip(axes[0], PANELS):
        for i, value in enumerate(lines):
            sel = cube[name].isel(rest)
            y = sel.isel({dims[1]: i}) if value is not None else sel
            units = cube[dims[1]].attrs.get("units", "") if value is not None else ""
            ax.plot(cube[x].values, np.asarray(y.values), marker="o", ms=3, color=f"C{i % 10}",
                    label=f"{dims[1]} {value:g} {units}".strip() if value is not None else None)  # fmt: skip
        ax.set_xlabel(f"{cube[x].attrs.get('long_name', x)} ({cube[x].attrs.get('units', '')})")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    if lines[0] is not None:
        axes[0][0].legend(fontsize=7)
    if title:
        fig.suptitle(title)
    return save_figure(fig, stem)
