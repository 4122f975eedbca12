"""Design optimisation figures (docs/design.md): Pareto fronts over the grid, the condition-to-design map and its
regret, and uncertainty bands beside the thesis' numbers."""

from __future__ import annotations

import numpy as np

from rftcore.output.figures.style import RAD_TO_DEG, new_figure, save_figure


def pareto_figure(fronts: list[dict], stem, title=None):
    """One panel per front: the grid's designs (grey dots, coloured by angle) and the front (line and markers).

    Each entry: "x", "y" (the front's objectives), "grid_x", "grid_y", "xlabel", "ylabel", "label".
    """
    fig, axes = new_figure(1, len(fronts), width=5.2 * len(fronts), height=4.0)
    for ax, f in zip(axes[0], fronts):
        ax.plot(f["grid_x"], f["grid_y"], ls="none", marker=".", color="0.6", label="grid designs")
        order = np.argsort(f["x"])
        ax.plot(np.asarray(f["x"])[order], np.asarray(f["y"])[order], "o-", ms=3, lw=1, color="C3", label=f["label"])
        ax.set_xlabel(f["xlabel"])
        ax.set_ylabel(f["ylabel"])
        ax.legend()
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    return save_figure(fig, stem)


def search_figure(searches: list[dict], stem, title=None):
    """v against the evaluation number of each search, the grid's best as a dashed line."""
    fig, axes = new_figure(1, 1, width=6.4, height=4.0)
    ax = axes[0][0]
    for i, s in enumerate(searches):
        v = np.asarray(s["values"], dtype=float)
        best = np.fmax.accumulate(np.where(np.isfinite(v), v, -np.inf))
        ax.plot(np.arange(1, len(v) + 1), best, color=f"C{i}", label=s["label"])
        ax.axhline(s["grid_best"], color=f"C{i}", ls="--", lw=0.8)
    ax.set_xlabel("simulations")
    ax.set_ylabel("best v so far (m/s); dashed: best grid point")
    ax.legend()
    ax.grid(alpha=0.3)
    if title:
        ax.set_title(title)
    return save_figure(fig, stem)


_LINESTYLES = ("-", "--", ":", "-.")


def _map_panels(ds, rows, stem, title, threshold=None, unsure=None):
    """Columns: gravity; x: omega; one line per mass (colour) and drawbar fraction (line style); a ring on each
    point where ``unsure`` (a boolean DataArray over the conditions) is true."""
    n_g = ds.sizes["gravity"]
    fig, axes = new_figure(len(rows), n_g, width=4.2 * n_g, height=3.2 * len(rows), sharex=True)
    omega = ds["omega"].values
    for c in range(n_g):
        one = ds.isel(gravity=c)
        for r, (name, label, scale) in enumerate(rows):
            ax = axes[r][c]
            for i, m in enumerate(ds["mass"].values):
                for j, f in enumerate(ds["drawbar_fraction"].values):
                    y = scale * one[name].isel(mass=i, drawbar_fraction=j).values
                    ax.plot(
                        omega,
                        y,
                        marker="o",
                        ms=3,
                        color=f"C{i}",
                        ls=_LINESTYLES[j % len(_LINESTYLES)],
                        label=f"m {m:g} kg, DB {f:g} mg",
                    )
                    if unsure is not None:
                        ring = unsure.isel(gravity=c, mass=i, drawbar_fraction=j).values
                        ax.plot(omega[ring], y[ring], ls="none", marker="o", ms=8, mfc="none", mec="k", mew=0.8)
            if threshold is not None:
                ax.axhline(100 * threshold, color="k", lw=0.8, ls="--")
            if "fixed_bend_angle_deg" in ds.attrs and "angle" in name:
                ax.axhline(ds.attrs["fixed_bend_angle_deg"], color="k", lw=0.8, ls="--")
            ax.set_title(f"{one['gravity_name'].values} (g = {float(one['gravity']):g} m/s2)")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if r == len(rows) - 1:
                ax.set_xlabel("omega (rad/s)")
    axes[0][0].legend(fontsize=6, ncol=1)
    fig.suptitle(title)
    return save_figure(fig, stem)


def design_map_figure(ds, stem, unsure=None):
    """The best bend angle by max v and by min cost of transport against omega (dashed: the fixed design; rings:
    ``unsure``, conditions whose best angles are unsure)."""
    rows = [
        ("best_bend_angle_v", "bend angle of max v (deg)", RAD_TO_DEG),
        ("best_bend_angle_cot", "bend angle of min CoT (deg)", RAD_TO_DEG),
    ]
    title = "condition-to-design map of the four-spoke (missing: no steady state"
    title += "; ringed: unsure, the searches met many failed designs)" if unsure is not None else ")"
    return _map_panels(ds, rows, stem, title, unsure=unsure)


def regret_figure(ds, stem, threshold=0.1):
    """The fixed design's regret in v and in cost of transport (percent; dashed: the threshold)."""
    rows = [
        ("regret_v", "v lost by the fixed design (%)", 100.0),
        ("regret_cost_of_transport", "CoT added by the fixed design (%)", 100.0),
    ]
    fixed = ds.attrs.get("fixed_bend_angle_deg", 160)
    title = f"regret of the fixed {fixed:g} deg design (missing: it has no steady state)"
    return _map_panels(ds, rows, stem, title, threshold=threshold)


def table_band_figure(rows, stem, title=None):
    """Table 2.4 with bands: per case and quantity the nominal with its 68% (thick) and 95% (thin) bands, the
    thesis' number as a cross; values over the thesis' (so that v and P share an axis)."""
    fig, axes = new_figure(1, 1, width=6.4, height=3.6)
    ax = axes[0][0]
    for i, r in enumerate(rows):
        ref = r["thesis"]
        ax.plot([i, i], [r["low_95"] / ref, r["high_95"] / ref], color="C0", lw=1)
        ax.plot([i, i], [r["low_68"] / ref, r["high_68"] / ref], color="C0", lw=5, alpha=0.6)
        ax.plot(i, r["nominal"] / ref, "o", color="C0")
        ax.plot(i, 1.0, "x", color="k")
    ax.set_xticks(range(len(rows)), [f"{r['case']}\n{r['quantity']}" for r in rows], fontsize=7)
    ax.set_ylabel("ours / thesis (x: thesis; bars: 68%, 95% bands)")
    ax.grid(alpha=0.3)
    if title:
        ax.set_title(title)
    return save_figure(fig, stem)


def angle_band_figure(groups: dict, stem, title=None):
    """Optimum angles against length / mass with bands: per group a panel, max-velocity and max-power angles,
    the thesis' as crosses."""
    fig, axes = new_figure(1, len(groups), width=5.0 * len(groups), height=3.8)
    for ax, (group, rows) in zip(axes[0], groups.items()):
        for k, name in enumerate(("max_velocity", "max_power")):
            sel = [r for r in rows if r["angle"] == name]
            x = np.array([r[group] for r in sel])
            ax.fill_between(
                x, [r["low_95_deg"] for r in sel], [r["high_95_deg"] for r in sel], color=f"C{k}", alpha=0.2
            )
            ax.fill_between(
                x, [r["low_68_deg"] for r in sel], [r["high_68_deg"] for r in sel], color=f"C{k}", alpha=0.4
            )
            ax.plot(x, [r["nominal_deg"] for r in sel], "o-", color=f"C{k}", label=f"{name} angle (ours, bands)")
            ax.plot(x, [r["thesis_deg"] for r in sel], "x", color="k", label="thesis" if k == 0 else None)
        ax.set_xlabel({"length": "L (m)", "mass": "m (kg)"}[group])
        ax.set_ylabel("angle (deg)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    if title:
        fig.suptitle(title)
    return save_figure(fig, stem)


def prediction_band_figure(curves: dict, stem, probabilities, title=None):
    """Chapter 3: measured v and P (with their spreads) against drawbar per load, and the predictions' 95% band
    (the range over the chi nodes) as vertical bars beside them."""
    fig, axes = new_figure(2, len(curves), width=5.0 * len(curves), height=6.4)
    for c, (wheel, cur) in enumerate(curves.items()):
        m = cur["measured"]
        loads = m["load"].values
        for r, (key, pred, spread, label, scale) in enumerate(
            (
                ("velocity", cur["v"], "velocity_spread", "v (mm/s)", 1e3),
                ("power", cur["power"], "power_spread", "P (W)", 1.0),
            )
        ):
            ax = axes[r][c]
            for k, load in enumerate(np.unique(loads)):
                sel = loads == load
                x = m["drawbar"].values[sel]
                ax.errorbar(
                    x,
                    scale * m[key].values[sel],
                    yerr=scale * m[spread].values[sel],
                    fmt="o",
                    color=f"C{k}",
                    ms=3,
                    label=f"measured, load {load:.1f} N",
                )
                lo, hi = np.nanmin(pred[:, sel], axis=0), np.nanmax(pred[:, sel], axis=0)
                ax.vlines(x + 0.4, scale * lo, scale * hi, color=f"C{k}", lw=3, alpha=0.5)
            ax.set_xlabel("drawbar (N)")
            ax.set_ylabel(label)
            ax.set_title(f"{wheel}: bars = predicted band over chi nodes {probabilities}", fontsize=7)
            ax.grid(alpha=0.3)
        axes[0][c].legend(fontsize=6)
    if title:
        fig.suptitle(title)
    return save_figure(fig, stem)
