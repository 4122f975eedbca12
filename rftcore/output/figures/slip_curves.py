"""Slip curves (docs/interaction.md): drawbar pull, sinkage and torque against slip, one colour per load.

Each curve is a dict of arrays as :func:`rftcore.api.interaction.slip_curve` or
:func:`~rftcore.api.interaction.dynamic_slip_curve` returns them ("slip", "drawbar_pull", "sinkage", "torque").
"""

from __future__ import annotations

import numpy as np

from rftcore.output.figures.style import new_figure, save_figure

PANELS = (
    ("drawbar_pull", "drawbar pull DP (N)", 1.0),
    ("sinkage", "sinkage h (mm)", 1e3),
    ("torque", "drive torque (N m)", 1.0),
)


def slip_curve_figure(groups, stem, title=None):
    """Three panels (DP, sinkage, torque against slip); returns the files written (``stem``.png and .pdf).

    ``groups``: a list of dicts, one per load: "label" (str), "quasi_static" (a slip curve: solid line),
    optionally "reference" (another quasi-static curve: thin dashed line, e.g. with the dynamic run's contact
    rule; its label "reference_label") and "dynamic" (markers; NaN points, i.e. not steady, left out).
    """
    fig, axes = new_figure(1, len(PANELS), width=12.0, height=3.8)
    axes = axes[0]
    for i, group in enumerate(groups):
        color = f"C{i}"
        for ax, (key, _, scale) in zip(axes, PANELS):
            qs = group["quasi_static"]
            ax.plot(qs["slip"], scale * np.asarray(qs[key]), color=color, lw=1.6, label=group["label"])
            ref = group.get("reference")
            if ref is not None:
                ax.plot(ref["slip"], scale * np.asarray(ref[key]), color=color, lw=0.9, ls="--")
            dyn = group.get("dynamic")
            if dyn is not None:
                ok = np.isfinite(dyn["slip"]) & np.isfinite(dyn[key])
                ax.plot(
                    np.asarray(dyn["slip"])[ok],
                    scale * np.asarray(dyn[key])[ok],
                    ls="none",
                    marker="o",
                    mfc="none",
                    color=color,
                    ms=5,
                )
    slips = np.concatenate([np.asarray(g["quasi_static"]["slip"], dtype=float) for g in groups])
    lo, hi = float(np.min(slips)), float(np.max(slips))
    pad = 0.05 * (hi - lo)
    off = sum(
        int(
            np.count_nonzero(
                (np.asarray(g["dynamic"]["slip"]) < lo - pad) | (np.asarray(g["dynamic"]["slip"]) > hi + pad)
            )
        )
        for g in groups
        if g.get("dynamic") is not None
    )
    for ax, (_, label, _) in zip(axes, PANELS):
        ax.set_xlim(lo - pad, hi + pad)  # the slip grid; dynamic points outside it are counted in the note
        ax.set_xlabel("slip s = 1 - v_x / (omega R)")
        ax.set_ylabel(label)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.grid(alpha=0.3)
    axes[0].legend(title="load", fontsize=8)
    notes = [
        "solid: quasi-static",
        *([groups[0].get("reference_label", "dashed: reference")] if groups and "reference" in groups[0] else []),
        *(["circles: dynamic (free wheel, drawbar = DP)"] if groups and "dynamic" in groups[0] else []),
        *([f"{off} dynamic points outside the slip range"] if off else []),
    ]
    axes[-1].text(0.02, 0.98, "\n".join(notes), transform=axes[-1].transAxes, va="top", fontsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    return save_figure(fig, stem)
