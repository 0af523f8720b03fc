"""Figures drawn from results (arrays in SI units; axes in mm, N, mm³)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def impact_summary(result, inputs, path, theory_volume=None):
    """Three panels of one impact: path-force curve, I_V(t) (with eq. 10 when given), and
    the final plastic depth of the grid spheres. Saves a PNG at ``path``."""
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    ax[0].plot(result["displacement"] * 1e3, result["force"], lw=1.2)
    ax[0].set_xlabel("indenter displacement [mm]")
    ax[0].set_ylabel("contact force [N]")
    ax[0].set_title("path-force curve")
    t_us = result["time"] * 1e6
    ax[1].plot(t_us, result["indentation_volume"] * 1e9, label="grid: $I_V(t)$")
    if theory_volume is not None:
        ax[1].axhline(theory_volume * 1e9, color="k", ls="--", label=r"eq. 10: $mV^2/2H$")
    ax[1].set_xlabel("time [µs]")
    ax[1].set_ylabel("indentation volume [mm³]")
    ax[1].legend(loc="lower right")
    ax2 = ax[1].twinx()
    ax2.plot(t_us, result["yield_area"] * 1e6, color="tab:orange", lw=0.8, alpha=0.7)
    ax2.set_ylabel("yielding area $A_y$ [mm²]", color="tab:orange")
    depth_um = result["final_depth"] * 1e6
    if len(depth_um):
        sc = ax[2].scatter(result["x"] * 1e3, result["y"] * 1e3, c=depth_um, s=6, cmap="viridis")
        ax[2].set_aspect("equal")
        ax[2].set_xlabel("x [mm]")
        ax[2].set_ylabel("y [mm]")
        ax[2].set_title(f"plastic depth, max {depth_um.max():.1f} µm")
        fig.colorbar(sc, ax=ax[2], label="plastic depth [µm]")
    else:
        ax[2].axis("off")
        ax[2].text(0.5, 0.5, "smooth plane: no grid", ha="center", va="center")
    if inputs.plane:
        target = "a smooth plane (Hertz)"
    else:
        mode = f"H = {inputs.hardness / 1e9:g} GPa" if inputs.plastic else "rigid (elastic)"
        target = f"a grid rs = {inputs.rs * 1e3:g} mm, ov = {inputs.ov:g}, {mode}"
    fig.suptitle(f"Impact of a steel sphere R = {inputs.indenter_radius * 1e3:g} mm at V = {inputs.velocity:g} m/s"
                 f" on {target}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return float(np.max(depth_um)) if len(depth_um) else 0.0


OV_COLORS = {1.5: "tab:blue", 2.0: "tab:orange", 3.0: "tab:green"}
RS_MARKERS = "os^D"


def impact_fig5(rows, curves, rs_values, ov_values, path):
    """Paper Fig. 5: elastic path-force curves of the rigid grids, one column per rs, with
    the smooth plane (Hertz) in each; top row linear, bottom row log-log (where the grid's
    softer start, a single contact with R* ~ rs, shows). rows/curves from the summary."""
    from matplotlib.lines import Line2D
    plane = [r for r in rows if r["sweep"] == "fig5" and r["plane"]]

    def draw(ax, d, f, log, **kw):
        if log:   # loading branch, in contact
            k = int(np.argmax(d)) + 1
            d, f = d[:k], f[:k]
            keep = (d > 0) & (f > 0)
            d, f = d[keep], f[keep]
        ax.plot(d * 1e3, f / 1e3, **kw)
    fig, axes = plt.subplots(2, len(rs_values), figsize=(4.2 * len(rs_values), 7.5), sharey="row")
    for col, rs in enumerate(rs_values):
        for log, ax in enumerate(axes[:, col]):
            for ov in ov_values:
                for r in rows:
                    if r["sweep"] == "fig5" and not r["plane"] and abs(r["rs_mm"] - rs * 1e3) < 1e-9 and r["ov"] == ov:
                        draw(ax, *curves[("fig5", r["name"])], log, color=OV_COLORS.get(ov))
            for r in plane:
                draw(ax, *curves[("fig5", r["name"])], log, color="k", ls="--")
            ax.grid(alpha=0.3, which="both")
        axes[0, col].set_title(f"rs = {rs * 1e3:g} mm")
        axes[1, col].set_xscale("log")
        axes[1, col].set_yscale("log")
        axes[1, col].set_xlim(1e-3, 1)
        axes[1, col].set_ylim(1e-1, 5e3)
        axes[1, col].set_xlabel("indenter displacement [mm]")
    axes[0, 0].set_ylabel("contact force [kN]")
    axes[1, 0].set_ylabel("contact force [kN] (log)")
    handles = [Line2D([], [], color=OV_COLORS.get(ov), label=f"rigid grid, ov = {ov:g}") for ov in ov_values]
    handles.append(Line2D([], [], color="k", ls="--", label="smooth plane (Hertz)"))
    axes[0, 0].legend(handles=handles, fontsize=8, loc="upper left")
    v = plane[0]["velocity"] if plane else float("nan")
    fig.suptitle(f"Elastic impact at V = {v:g} m/s of a steel sphere R = 10 mm: rigid grids vs smooth plane")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def impact_fig6(rows, sweep, x_key, rs_values, ov_values, path):
    """Paper Fig. 6a (x_key 'velocity') or 6b ('hardness_GPa'): final I_V of the 12 grids
    against eq. 10, and the ratio I_V / eq. 10 against eq. 10's volume."""
    from .impact import ImpactInputs
    sel = [r for r in rows if r["sweep"] == sweep]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(13, 4.8))
    for rs, marker in zip(rs_values, RS_MARKERS):
        for ov in ov_values:
            pts = sorted((r[x_key], r["I_V_mm3"], r["I_V_theory_mm3"]) for r in sel
                         if abs(r["rs_mm"] - rs * 1e3) < 1e-9 and r["ov"] == ov)
            if not pts:
                continue
            x, iv, th = (np.array(c) for c in zip(*pts))
            kw = dict(color=OV_COLORS.get(ov), marker=marker, ms=5, lw=0.8, label=f"rs {rs * 1e3:g} mm, ov {ov:g}")
            ax.plot(x, iv, **kw)
            ax2.plot(th, iv / th, **kw)
    xs = np.array(sorted({r[x_key] for r in sel})) if sel else np.array([])
    if len(xs):
        grid_x = np.linspace(xs.min(), xs.max(), 200)
        if x_key == "velocity":
            h = sel[0]["hardness_GPa"] * 1e9
            th = [ImpactInputs(velocity=v, hardness=h).theory_volume() * 1e9 for v in grid_x]
            ax.set_xlabel("impact speed V [m/s]")
            title = f"H = {h / 1e9:g} GPa"
        else:
            v = sel[0]["velocity"]
            th = [ImpactInputs(velocity=v, hardness=h * 1e9).theory_volume() * 1e9 for h in grid_x]
            ax.set_xlabel("hardness H [GPa]")
            title = f"V = {v:g} m/s"
        ax.plot(grid_x, th, "k--", lw=1.5, label=r"eq. 10: $mV^2/2H$")
    ax.set_ylabel("final indentation volume $I_V$ [mm³]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax2.axhline(1, color="k", ls="--", lw=1)
    ax2.axvline(20, color="grey", ls=":", lw=1)
    ax2.set_xlabel("eq. 10 volume [mm³]")
    ax2.set_ylabel("$I_V$ / eq. 10")
    ax2.grid(alpha=0.3)
    fig.suptitle(f"Plastic impact of a steel sphere R = 10 mm on the 12 grids, {title if len(xs) else ''}")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def calibration_fig13(simulated, measurements, ball_radius, path):
    """Paper Fig. 13: indent depth and diameter against load, one line per H (simulated
    grid), the ideal-plastic estimate h = F/(2 pi R H), d = 2 sqrt(2 R h) dashed, and the
    measurements if given (labelled by their source; synthetic data is said to be so)."""
    from .theory import ideal_plastic_depth
    fig, (ax_d, ax_w) = plt.subplots(1, 2, figsize=(12, 4.6))
    cmap = plt.get_cmap("viridis")
    hs = sorted(simulated)
    for k, h in enumerate(hs):
        c = simulated[h]
        color = cmap(k / max(1, len(hs) - 1))
        label = f"grid, H = {h / 1e9:g} GPa"
        ax_d.plot(c["load"], c["depth"] * 1e3, "o-", color=color, ms=4, label=label)
        ax_w.plot(c["load"], c["diameter"] * 1e3, "o-", color=color, ms=4, label=label)
        f = np.linspace(0, max(c["load"]), 100)
        hid = np.array([ideal_plastic_depth(x, ball_radius, h) for x in f])
        ax_d.plot(f, hid * 1e3, "--", color=color, lw=0.8)
        ax_w.plot(f, 2 * np.sqrt(2 * ball_radius * hid) * 1e3, "--", color=color, lw=0.8)
    ax_d.plot([], [], "k--", lw=0.8, label="ideal plastic, F/(2πRH)")
    if measurements:
        sources = sorted({m.source or "measured" for m in measurements})
        for src in sources:
            sel = [m for m in measurements if (m.source or "measured") == src]
            label = f"{src} (synthetic example, not measured)" if "synthetic" in src.lower() else src
            for ax, key in ((ax_d, "depth"), (ax_w, "diameter")):
                ax.plot([m.load for m in sel], [getattr(m, key) * 1e3 for m in sel], "ks", mfc="none", ms=6,
                        label=label)
    ax_d.set_ylabel("maximal depth [mm]")
    ax_w.set_ylabel("indent diameter [mm]")
    for ax in (ax_d, ax_w):
        ax.set_xlabel("normal load [N]")
        ax.grid(alpha=0.3)
    ax_d.legend(fontsize=8)
    fig.suptitle(f"Spherical indentation, ball {2 * ball_radius * 1e3:.2f} mm: simulated grid vs ideal plasticity")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
