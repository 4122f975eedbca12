"""A user wheel's cube over the conditions (``rft sweep``, target ``wheel_sweeps``; docs/outlines.md): v and P
against the first swept condition, one line per value of the second (further ones at their first value); a cube
of the 3D law adds the lateral force."""

from __future__ import annotations

import numpy as np

from rftcore.output.figures.style import new_figure, save_figure

PANELS = (("v_avg", "mean speed v (m/s)"), ("power_avg", "mean power P (W)"))
#: What a cube of the 3D law adds (``fy_avg``, api.rft3d.FIELD_ATTRS).
PANELS_3D = (("fy_avg", "mean lateral force F_y (N)"),)


def _shown(cube, dim):
    """A dimension's coordinate as the figure shows it: in degrees where the cube has them (``<dim>_deg``)."""
    return cube[f"{dim}_deg"] if f"{dim}_deg" in cube.coords else cube[dim]


def wheel_sweep_figure(cube, stem, title=None):
    """Two panels (v, P; three with F_y under the 3D law) of a :func:`rftcore.api.cubes.condition_cube`; points that
    are not ok are gaps (NaN); angles in degrees.  Returns the files written (``stem``.png and .pdf)."""
    dims = list(cube["v_avg"].dims)
    x = _shown(cube, dims[0])
    rest = {d: 0 for d in dims[2:]}
    lines = _shown(cube, dims[1]) if len(dims) > 1 else None
    panels = PANELS + (PANELS_3D if "fy_avg" in cube else ())
    fig, axes = new_figure(1, len(panels), width=4.5 * len(panels), height=3.6)
    for ax, (name, label) in zip(axes[0], panels):
        for i, value in enumerate(lines.values if lines is not None else [None]):
            sel = cube[name].isel(rest)
            y = sel.isel({dims[1]: i}) if value is not None else sel
            units = lines.attrs.get("units", "") if value is not None else ""
            ax.plot(x.values, np.asarray(y.values), marker="o", ms=3, color=f"C{i % 10}",
                    label=f"{dims[1]} {value:g} {units}".strip() if value is not None else None)  # fmt: skip
        ax.set_xlabel(f"{cube[dims[0]].attrs.get('long_name', dims[0])} ({x.attrs.get('units', '')})")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    if lines is not None:
        axes[0][0].legend(fontsize=7)
    if title:
        fig.suptitle(title)
    return save_figure(fig, stem)
