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
    sc = ax[2].scatter(result["x"] * 1e3, result["y"] * 1e3, c=depth_um, s=6, cmap="viridis")
    ax[2].set_aspect("equal")
    ax[2].set_xlabel("x [mm]")
    ax[2].set_ylabel("y [mm]")
    ax[2].set_title(f"plastic depth, max {depth_um.max():.1f} µm")
    fig.colorbar(sc, ax=ax[2], label="plastic depth [µm]")
    mode = "elastic (rigid grid)" if inputs.elastic else f"H = {inputs.hardness / 1e9:g} GPa"
    fig.suptitle(f"Impact of a steel sphere R = {inputs.indenter_radius * 1e3:g} mm at V = {inputs.velocity:g} m/s"
                 f" on a grid rs = {inputs.rs * 1e3:g} mm, ov = {inputs.ov:g}, {mode}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return np.nanmax(depth_um)
