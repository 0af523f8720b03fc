"""The impact parameter sweeps behind the paper's Figs. 5 and 6 (spec section 5).

Chosen so that eq. 10's I_V = m V²/2H spans from about 1 mm³ to well above 20 mm³ for the
R_p = 1 cm steel indenter (m = 33.5 g):
  fig5   elastic, V = 60 m/s: the 12 rigid grids and the smooth plane;
  fig6a  H = 1.7 GPa, V in 10..70 m/s: I_V^th = 0.99, 3.9, 8.9, 15.8, 24.6, 35.5, 48.3 mm³;
  fig6b  V = 45 m/s, H in 0.75..8 GPa: I_V^th = 45.2, 33.9, 22.6, 17.0, 11.3, 6.8, 4.2 mm³.
Each run is one ``yade -n -x scripts/impact.py`` process; its file name encodes its inputs.
"""
from dataclasses import dataclass

from .grid import PAPER_GRIDS

FIG5_VELOCITY = 60.0
FIG6A_HARDNESS = 1.7e9
FIG6A_VELOCITIES = (10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0)
FIG6B_VELOCITY = 45.0
FIG6B_HARDNESSES = (0.75e9, 1.0e9, 1.5e9, 2.0e9, 3.0e9, 5.0e9, 8.0e9)


@dataclass(frozen=True)
class Run:
    """One impact: grid (rs [m], ov) or the plane, V [m/s], H [Pa] or elastic."""
    sweep: str
    rs: float
    ov: float
    velocity: float
    hardness: float = 1.7e9
    elastic: bool = False
    plane: bool = False

    @property
    def name(self):
        if self.plane:
            return f"plane_V{self.velocity:g}"
        grid = f"rs{self.rs * 1e3:g}_ov{self.ov:g}_V{self.velocity:g}"
        return grid + ("_elastic" if self.elastic else f"_H{self.hardness / 1e9:g}")

    def args(self):
        """Command-line arguments of scripts/impact.py for this run."""
        a = ["--velocity", f"{self.velocity!r}"]
        if self.plane:
            return a + ["--plane"]
        a += ["--rs", f"{self.rs * 1e3!r}", "--ov", f"{self.ov!r}"]
        return a + (["--elastic"] if self.elastic else ["--hardness", f"{self.hardness / 1e9!r}"])

    def inputs(self):
        from .impact import ImpactInputs
        return ImpactInputs(rs=self.rs if not self.plane else 0.25e-3, ov=self.ov, velocity=self.velocity,
                            hardness=self.hardness, elastic=self.elastic, plane=self.plane)

    def cost(self):
        """Relative cost estimate, spheres built x steps ~ (footprint / d)² / rs, for scheduling."""
        if self.plane:
            return 1.0
        return (self.inputs().footprint_radius() * self.ov / self.rs)**2 / self.rs


def runs(sweep, grids=PAPER_GRIDS):
    """The runs of a sweep ('fig5', 'fig6a', 'fig6b'); ``grids``: (rs, ov) pairs."""
    if sweep == "fig5":
        return [Run("fig5", rs, ov, FIG5_VELOCITY, elastic=True) for rs, ov in grids] + \
            [Run("fig5", 0.0, 1.0, FIG5_VELOCITY, plane=True)]
    if sweep == "fig6a":
        return [Run("fig6a", rs, ov, v, FIG6A_HARDNESS) for rs, ov in grids for v in FIG6A_VELOCITIES]
    if sweep == "fig6b":
        return [Run("fig6b", rs, ov, FIG6B_VELOCITY, h) for rs, ov in grids for h in FIG6B_HARDNESSES]
    raise ValueError(f"unknown sweep {sweep!r}: choose fig5, fig6a or fig6b")


SWEEPS = ("fig5", "fig6a", "fig6b")
