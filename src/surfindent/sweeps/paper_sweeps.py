"""The parameter sweeps behind the paper's figures: impact (Figs. 5, 6) and compression (9, 10).

Impact (spec section 5), chosen so that eq. 10's I_V = m V²/2H spans from about 1 mm³ to well above 20 mm³ for the
R_p = 1 cm steel indenter (m = 33.5 g):
  fig5   elastic, V = 60 m/s: the 12 rigid grids and the smooth plane;
  fig6a  H = 1.7 GPa, V in 10..70 m/s: I_V^th = 0.99, 3.9, 8.9, 15.8, 24.6, 35.5, 48.3 mm³;
  fig6b  V = 45 m/s, H in 0.75..8 GPa: I_V^th = 45.2, 33.9, 22.6, 17.0, 11.3, 6.8, 4.2 mm³.
Each run is one ``yade -n -x scripts/impact.py`` process; its file name encodes its inputs.
Compression (spec section 6): the 12 grids x {elastic, plastic H = 5 GPa} and the smooth
plane, one ``yade -n -x scripts/compression.py`` process each. Values reach the scripts
through :meth:`surfindent.models.units.Quantity.argument`.
"""
import os
from dataclasses import dataclass

from ..models.grid import CHOSEN_GRID, PAPER_GRIDS
from ..models.units import quantity
from ..paths import REPO
from ..scenarios.impact import ImpactInputs
from .process_pool import Job

SCRIPTS = os.path.join(REPO, "scripts")
GRID_SETS = {"all": PAPER_GRIDS,
             "chosen": (CHOSEN_GRID,),                                    # rs = 0.15 mm, ov = 2
             "coarsest": tuple(g for g in PAPER_GRIDS if g[0] >= 0.25e-3),   # rs = 0.25 mm
             "coarse": tuple(g for g in PAPER_GRIDS if g[0] >= 0.15e-3),   # quick look
             "medium": tuple(g for g in PAPER_GRIDS if g[0] >= 0.10e-3),
             "finest": tuple(g for g in PAPER_GRIDS if g[0] < 0.10e-3)}    # rs = 0.05 mm: hours

FIG5_VELOCITY = 60.0
FIG6A_HARDNESS = 1.7e9
FIG6A_VELOCITIES = (10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0)
FIG6B_VELOCITY = 45.0
FIG6B_HARDNESSES = (0.75e9, 1.0e9, 1.5e9, 2.0e9, 3.0e9, 5.0e9, 8.0e9)


@dataclass(frozen=True)
class Run:
    """One impact of a sweep: grid (rs [m], ov) or the plane, V [m/s], H [Pa] or elastic."""
    sweep: str
    rs: float
    ov: float
    velocity: float
    hardness: float = 1.7e9
    elastic: bool = False
    plane: bool = False

    @property
    def name(self) -> str:
        """File name of the run (without .h5): its inputs."""
        if self.plane:
            return f"plane_V{self.velocity:g}"
        grid = f"rs{self.rs * 1e3:g}_ov{self.ov:g}_V{self.velocity:g}"
        return grid + ("_elastic" if self.elastic else f"_H{self.hardness / 1e9:g}")

    def args(self) -> list:
        """Command-line arguments of scripts/impact.py for this run (list of str)."""
        a = quantity("velocity").argument(self.velocity)
        if self.plane:
            return a + ["--plane"]
        a += quantity("rs").argument(self.rs) + quantity("ov").argument(self.ov)
        return a + (["--elastic"] if self.elastic else quantity("hardness").argument(self.hardness))

    def inputs(self) -> ImpactInputs:
        """The run's inputs as the scenario sees them."""
        return ImpactInputs(rs=self.rs if not self.plane else 0.25e-3, ov=self.ov, velocity=self.velocity,
                            hardness=self.hardness, elastic=self.elastic, plane=self.plane)

    def cost(self) -> float:
        """Relative cost estimate, spheres built x steps ~ (footprint / d)² / rs, for scheduling."""
        if self.plane:
            return 1.0
        return (self.inputs().footprint_radius() * self.ov / self.rs)**2 / self.rs


def runs(sweep: str, grids=PAPER_GRIDS) -> list:
    """The runs of an impact sweep.

    Parameters
    ----------
    sweep : {"fig5", "fig6a", "fig6b"}
    grids : sequence of (rs [m], ov), optional

    Returns
    -------
    list of Run
    """
    if sweep == "fig5":
        return [Run("fig5", rs, ov, FIG5_VELOCITY, elastic=True) for rs, ov in grids] + \
            [Run("fig5", 0.0, 1.0, FIG5_VELOCITY, plane=True)]
    if sweep == "fig6a":
        return [Run("fig6a", rs, ov, v, FIG6A_HARDNESS) for rs, ov in grids for v in FIG6A_VELOCITIES]
    if sweep == "fig6b":
        return [Run("fig6b", rs, ov, FIG6B_VELOCITY, h) for rs, ov in grids for h in FIG6B_HARDNESSES]
    raise ValueError(f"unknown sweep {sweep!r}: choose fig5, fig6a or fig6b")


SWEEPS = ("fig5", "fig6a", "fig6b")


def impact_jobs(sweeps, grids, runs_dir: str, extra_args=()) -> list:
    """The impact sweeps as jobs of the process pool.

    Parameters
    ----------
    sweeps : sequence of str
        Names from :data:`SWEEPS`.
    grids : sequence of (rs [m], ov)
    runs_dir : str
        Each run writes ``<runs_dir>/<sweep>/<run>.h5``.
    extra_args : sequence of str, optional
        More arguments of every run (e.g. ``--grid-convention paper``).

    Returns
    -------
    list of Job
    """
    script = os.path.join(SCRIPTS, "impact.py")
    return [Job(f"{sweep}/{run.name}", script, run.args() + ["--quiet", *extra_args],
                os.path.join(runs_dir, sweep, run.name + ".h5"), run.cost())
            for sweep in sweeps for run in runs(sweep, grids)]


CRUSHING_RUNS = (  # (sand, plates, hardness [Pa], wet, load factor, approach speed factor)
    ("GB", "indentable", 2.5e9, True, 1.0, 1.0), ("GB", "rigid", None, True, 1.0, 1.0),
    ("GB", "indentable", 6e9, True, 1.0, 1.0), ("AT", "rigid", None, True, 1.0, 1.0),
    ("AT", "indentable", 2.5e9, True, 1.0, 1.0), ("AT", "indentable", 6e9, True, 1.0, 1.0),
    ("GB", "indentable", 2.5e9, False, 1.0, 1.0),                       # dry
    ("GB", "indentable", 2.5e9, True, 0.8, 1.0), ("GB", "indentable", 2.5e9, True, 1.2, 1.0),   # load +-20 %
    ("GB", "indentable", 2.5e9, True, 1.0, 0.5))                        # half the approach speed


def crushing_jobs(preset: str, runs_dir: str, runs=CRUSHING_RUNS, density_scaling: float = 1.0) -> list:
    """The crushing runs of the paper's Sec. 5 (and the checks of the load and the speed) as jobs.

    Parameters
    ----------
    preset : {"full", "small"}
    runs_dir : str
        Each run writes ``<runs_dir>/<name>.h5``.
    runs : sequence of tuple, optional
        (sand, plates, hardness [Pa] or None, wet, load factor, approach speed factor).
    density_scaling : float, optional
        Of every run (``--density-scaling``; names end in ``_mass<K>`` unless it is 1).

    Returns
    -------
    list of Job
    """
    from ..scenarios.crushing_scene import CrushingInputs
    script = os.path.join(SCRIPTS, "crushing.py")
    out = []
    for sand, plates, hardness, wet, load, speed in runs:
        args = ["--preset", preset, "--sand", sand, "--plates", plates, "--quiet"]
        name = f"{sand}_{preset}_{'rigid' if hardness is None else f'H{hardness / 1e9:g}'}_{'wet' if wet else 'dry'}"
        if hardness is not None:
            args += quantity("hardness").argument(hardness)
        if not wet:
            args.append("--dry")
        if load != 1.0:
            args += quantity("load-factor").argument(load)
            name += f"_load{load:g}"
        if speed != 1.0:
            args += quantity("approach-speed").argument(speed * CrushingInputs.approach_speed)
            name += f"_speed{speed:g}"
        if density_scaling != 1.0:
            args += quantity("density-scaling").argument(density_scaling)
            name += f"_mass{density_scaling:g}"
        out.append(Job(name, script, args, os.path.join(runs_dir, name + ".h5"), 1.0))
    return out


COMPRESSION_MODES = ("elastic", "plastic", "plane")
COMPRESSION_HARDNESS = 5e9


def compression_jobs(preset: str, sand: str, modes, runs_dir: str, hardness: float = COMPRESSION_HARDNESS,
                     grids=PAPER_GRIDS, extra_args=()) -> list:
    """The compression runs of Figs. 9 and 10 as jobs of the process pool.

    Parameters
    ----------
    preset : {"small", "full"}
    sand : {"GB", "AT"}
    modes : sequence of str
        From :data:`COMPRESSION_MODES`.
    runs_dir : str
        Each run writes ``<runs_dir>/<sand>_<preset>_<grid>_<mode>.h5``.
    hardness : float, optional
        H of the plastic runs [Pa].
    grids : sequence of (rs [m], ov), optional
    extra_args : sequence of str, optional
        More arguments of every run.

    Returns
    -------
    list of Job
    """
    script = os.path.join(SCRIPTS, "compression.py")
    out = []
    for mode in modes:
        for g in [None] if mode == "plane" else grids:
            args = ["--preset", preset, "--sand", sand, "--mode", mode, "--quiet", *extra_args]
            if g is None:
                name, cost = f"{sand}_{preset}_plane_plane", 1.0
            else:
                rs, ov = g
                args += quantity("rs").argument(rs) + quantity("ov").argument(ov)
                tag = f"H{hardness / 1e9:g}" if mode == "plastic" else mode
                name, cost = f"{sand}_{preset}_rs{rs * 1e3:g}_ov{ov:g}_{tag}", 1.0 + (ov / (rs * 1e3))**2 * 1e-3
            if mode == "plastic":
                args += quantity("hardness").argument(hardness)
            out.append(Job(name, script, args, os.path.join(runs_dir, name + ".h5"), cost))
    return out
