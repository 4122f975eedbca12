"""Figures of thesis section 2.4.1-2.4.2 from the datasets of :mod:`rftcore.analysis.variational`.

Fig. 2-17: optimum pulled curves (both solvers, both measures); Fig. 2-19:
F_x and tau of the pulled triangle against its vertex depth; Fig. 2-20:
F_x / tau with its optimum and the thesis' 0.3 marked.
"""

from __future__ import annotations

import numpy as np

from rftcore.output.figures.style import new_figure, save_figure

STEMS = {
    "fig_2_17": "fig_2_17_optimum_curve",
    "fig_2_19": "fig_2_19_pulled_force_torque",
    "fig_2_20": "fig_2_20_pulled_ratio",
}
_SOLVER_STYLE = {
    "euler_lagrange": dict(color="C0", lw=2.2, label="Euler-Lagrange"),
    "direct": dict(color="C1", lw=1.0, ls="--", marker=".", ms=3, label="direct (discretised)"),
}


def figure_2_17(curves, stem):
    """Optimum curves psi(z), one panel per measure (the ds optimum is far wider: separate scales)."""
    names = [str(n) for n in curves["measure_name"].values]
    fig, axes = new_figure(1, len(names), width=3.4 * len(names), height=4.2)
    height = float(curves.attrs["height"])
    depth = curves["depth"].values
    for i, (ax, name) in enumerate(zip(axes[0], names)):
        for solver, style in _SOLVER_STYLE.items():
            psi = curves[f"psi_{solver}"].isel(measure=i).values
            w = curves.attrs[f"width_fraction_{solver}_{name}"]
            v = curves.attrs[f"vertex_depth_fraction_{solver}_{name}"]
            ax.plot(psi, depth, **{**style, "label": f"{style['label']}: width {w:.3f} H, vertex {v:.3f} H"})
        ax.plot([0, 0], [0, height], color="0.6", lw=0.8, ls=":")
        thesis_w, thesis_v = curves.attrs["thesis_width_fraction"], curves.attrs["thesis_vertex_depth_fraction"]
        ax.plot(
            [0, thesis_w * height, 0],
            [0, thesis_v * height, height],
            color="k",
            lw=0.8,
            ls="-.",
            label=f"thesis: width {thesis_w:.2f} H, vertex {thesis_v:.2f} H",
        )
        ax.set_ylim(height * 1.02, -0.02 * height)  # depth grows downward
        ax.set_xlabel(r"horizontal offset $\psi$ (m)")
        ax.set_ylabel("depth below the axle z (m)")
        measure = "dz (eqs. 2.18-2.19 as printed)" if name == "dz" else "ds (arc length)"
        ax.set_title(f"measure {measure}")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), fontsize=6.5)  # below: the curves fill the axes
    fig.suptitle(
        f"Fig. 2-17: optimum pulled curve ({curves.attrs['objective']}, |psi'| <= {curves.attrs['max_slope']:g})",
        fontsize=9,
    )
    return save_figure(fig, stem)


def figure_2_19(pulled, stem):
    """F_x (N) and tau (N m) of the pulled triangle against the vertex depth."""
    fig, axes = new_figure()
    ax = axes[0, 0]
    x = pulled["vertex_depth_fraction"].values
    ax.plot(x, pulled["F_x"].values, color="C0", label="F_x (segment forces, ds)")
    ax.plot(x, pulled["F_x_dz"].values, color="C0", ls=":", label="F_x (eq. 2.18, dz)")
    ax.set_xlabel("vertex depth / height (-)")
    ax.set_ylabel(r"force $F_x$ (N)", color="C0")
    twin = ax.twinx()
    twin.plot(x, pulled["tau"].values, color="C3", label=r"$\tau$ (segment forces, ds)")
    twin.plot(x, pulled["tau_dz"].values, color="C3", ls=":", label=r"$\tau$ (eq. 2.19, dz)")
    twin.set_ylabel(r"torque $\tau$ (N m)", color="C3")
    lines = ax.get_lines() + twin.get_lines()
    ax.legend(lines, [line.get_label() for line in lines], loc="best")
    ax.set_title(
        f"Fig. 2-19: pulled triangle, height {pulled.attrs['height']:g} m, width {pulled.attrs['width']:.3g} m"
    )
    return save_figure(fig, stem)


def figure_2_20(pulled, stem):
    """F_x / tau (1/m) against the vertex depth, our optimum and the thesis' 0.3 marked."""
    fig, axes = new_figure()
    ax = axes[0, 0]
    x = pulled["vertex_depth_fraction"].values
    height = float(pulled.attrs["height"])
    ax.plot(x, pulled["ratio"].values, color="C0", label="segment forces (ds)")
    ax.plot(x, pulled["ratio_dz"].values, color="C2", ls=":", label="eqs. 2.18-2.19 (dz)")
    best, best_ratio = pulled.attrs["optimum_vertex_depth_fraction"], pulled.attrs["optimum_ratio"]
    ax.plot([best], [best_ratio], "o", color="C0", label=f"optimum {best:.3f} H")
    ax.plot(
        [pulled.attrs["optimum_vertex_depth_fraction_dz"]],
        [pulled.attrs["optimum_ratio_dz"]],
        "s",
        color="C2",
        mfc="none",
        label=f"optimum (dz) {pulled.attrs['optimum_vertex_depth_fraction_dz']:.3f} H",
    )
    ax.axvline(
        pulled.attrs["thesis_optimum_vertex_depth_fraction"],
        color="k",
        ls="-.",
        lw=0.8,
        label=f"thesis optimum {pulled.attrs['thesis_optimum_vertex_depth_fraction']:.1f} H",
    )
    ax.axhline(1.5 / height, color="0.6", ls=":", lw=0.8, label="straight vertical bar, 3 / (2 H)")
    ax.set_xlabel("vertex depth / height (-)")
    ax.set_ylabel(r"force to torque ratio $F_x/\tau$ (m$^{-1}$)")
    ax.set_title("Fig. 2-20: pulled triangle")
    ax.legend(loc="best")
    ax.set_ylim(bottom=min(np.nanmin(pulled["ratio"].values), np.nanmin(pulled["ratio_dz"].values)) * 0.98)
    return save_figure(fig, stem)
