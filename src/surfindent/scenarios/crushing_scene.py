"""The scene of a sand-grain crushing: one grain between two steel plates (the paper's Sec. 5).

Both plates are the chosen grid (rs = 0.15 mm, ov = 2) of side ``plate_size`` centred on
the grain (the paper's 1 cm x 1 cm surface grids, Sec. 3.1, for the full preset): the
bottom one faces up with its free face at z = 0, the top one faces down, its free face just
above the grain; each has its own flow rule (a :class:`~surfindent.dem.surface.Surface`).
A rigid plate is a surface that never yields (H = :data:`RIGID_HARDNESS`), so both modes
move the top plate the same way (its rigid ``plate_velocity``). The plates touch each
other once the grain's fragments are pressed into them (masks GRID and GRID_TOP meet, by
Hertz-Mindlin steel on steel).

The grain (``grain``): one sphere, which the breakage law splits, or an agglomerate of bonded spheres
(:mod:`surfindent.dem.agglomerate`), which breaks by its bonds; the top plate starts just above the grain's
envelope.

The load (``load_on``): "plates" (the default) is the nominal pressure times the plates'
area, the wheel-rail pressure over a patch much larger than a grain, which the plates carry
between them where they touch and the cluster carries where it lies; "grain" is the
pressure times the grain's cross-section pi d0²/4 (the project's earlier reading). Why
"plates" is the default: README, "Sand-grain crushing".

Materials: the grain is sand (Table 2: E, nu, friction, density) as the plugin's SandMat:
sand-sand contacts follow its sand law (``sand_law``: "hertz", the paper's Hertz-Mindlin,
or "linear", YADE's cohesive-frictional stiffness; Coulomb friction; in wet conditions
bonds of strength ``cohesion`` times the smaller radius squared that form whenever two
fragments touch: the wet clusters; the force counts from the overlap a contact is found at,
so the overlapping fragments of a break start without elastic energy, and that rest overlap
shrinks at ``release_speed``, so they push apart at a set pace); everything with
steel (STEEL, Table 2) follows Hertz-Mindlin with the sand's e_n, sand-steel contacts with Table 2's steel
friction 0.4 (the smaller of the pair), the plates' steel-steel contacts with the conditions' steel-steel
friction (STEEL_STEEL_FRICTION: 0.1 wet, 0.35 dry, the shearing's; Table 2's other steel value, 0.2, is the
hardness test's ball on the surface). The sand law has no
viscous damping, so NewtonIntegrator's numerical damping (``damping``) takes the energy the
breaks release.
"""
import math
from dataclasses import dataclass, replace
from typing import Optional

from ..dem import agglomerate, masks
from ..dem.bodies import add_grains, add_grid, frict_mat, sand_mat
from ..dem.engines import sand_engines, time_stepper
from ..models.flow_rule import DEFAULT_MOTION
from ..dem.surface import BOTTOM, TOP, Surface
from ..models.breakage_law import PATTERNS, BreakageLaw
from ..models.grid import CHOSEN_GRID, GridSpec, scene_area_per_sphere
from ..models.inputs import check, choice, flag, from_flat, integer, number, option_name, specs, to_flat
from ..models.materials import SANDS, STEEL, STEEL_STEEL_FRICTION
from ..models.shared_inputs import DT_SAFETY, GRID_CONVENTION, HARDNESS, IMPLEMENTATION, MOTION, OV, RS, SAND, SEED

GRAIN_DIAMETERS = {"GB": 1.54e-3, "AT": 1.25e-3}   # the initial grains (docs/model.md §5.5) [m]
PLATES = ("rigid", "indentable")
LOADS = ("plates", "grain")                         # what the nominal pressure acts on
SAND_LAWS = ("hertz", "linear")
RELEASE_BUDGETS = ("none", "breaks")                # what pays the rest overlaps' release (docs/model.md §5.5)
RIGID_HARDNESS = 1e30                               # a surface that never yields [Pa]
GRAINS = ("sphere", "agglomerate")                  # the grain's representation (docs/model.md §5.5)
SAND_CONTACTS = ("plain", "damped")                 # the sand-sand contacts' physics (docs/model.md §6.4)
ROLLING_CONTACTS = ("sand", "all")                  # the contacts that resist rolling (docs/model.md §6.4)
# The crushing model of the committed runs (the final states in data/states/crushing/), the defaults until
# 2026-12-25: a sphere grain split by the breakage law, plain sand contacts, NewtonIntegrator's damping 0.2, free
# rolling, wet bonds of 1 GPa r². The inputs that give it, whatever the defaults: CrushingInputs(**EARLIER_MODEL), on
# the command line earlier_model_options()
EARLIER_MODEL = dict(grain="sphere", sand_contacts="plain", damping=0.2, rolling_resistance=0.0,
                     rolling_contacts="sand", cohesion=1e9)
# the damped sand contacts' rolling resistance eta: the smallest that gives a dry sand's angle of repose, 30-35 deg
# (docs/validation.md, "The rolling resistance's value, calibrated on the angle of repose") [-]
ROLLING_RESISTANCE = 0.3
# the wet bonds' strength: the smallest of 1, 10, 100 and 1,000 MPa at which the wet AT bench grain (0.8 mm, seed 1)
# unloaded keeps 90 % of its mass in one bonded cluster, the tests' one large cluster (docs/validation.md, "The
# defaults, and the wet bonds' strength"); 100 MPa with free rolling on the plates, 1,000 MPa since the plates'
# contacts resist rolling too (AT keeps 0.857 at 100 MPa, 0.997 at 1,000; "Rolling resistance on the plates too") [Pa]
WET_BOND_STRENGTH = 1e9
# the agglomerate's grain bonds: the strength at which a 0.8 mm grain of 80 um spheres (seed 1, dry) peaks at the
# breakage law's sigma_0 d^2 = 55 N between rigid plates (docs/validation.md, "A grain of bonded spheres") [Pa]
GRAIN_BOND_STRENGTH = 1.4e9
# the collider's Verlet distance, in breakage limits: YADE's default (half the smallest radius
# when the scene is built, here a grid sphere's 75 um) gave every fragment of 0.05-0.1 mm a
# bound larger than itself: 26,800 potential contacts beside 6,433 real ones at 1,900 fragments
VERLET_FRACTION = 0.05


@dataclass(frozen=True)
class CrushingPreset:
    """A size of the crushing.

    Attributes
    ----------
    name : str
    d_limit : float
        Breakage limit [m]: fragments of smaller diameter never break.
    agglomerate_diameter : float or None
        An agglomerate's grain diameter [m] where ``grain_diameter`` is not given; None: the sand's.
    plate_size : float or None
        Side of each plate [m]; None: ``plate_factor`` grain diameters.
    plate_factor : float
        Plate side per grain diameter [-], when ``plate_size`` is None.
    unload_lift : float
        The unloading test's lift of the top plate [m] where ``unload_lift`` is not given.
    """
    name: str
    d_limit: float
    agglomerate_diameter: Optional[float] = None
    plate_size: Optional[float] = None
    plate_factor: float = 3.0
    unload_lift: float = 0.5e-3


# full: the paper's 1 cm plates, the sand's grain; small (a smoke test, a minute or two): a sphere grain of the sand's
# size breaks three times at most (1.54 -> 1.22 -> 0.97 mm), an agglomerate is a 0.4 mm grain (64 spheres of 80 um);
# the small preset's unloading lift is 0.05 mm, an eighth of its agglomerate (the full 0.5 mm took longer than the
# crushing)
PRESETS = {"full": CrushingPreset("full", 0.1e-3, plate_size=10e-3),
           "small": CrushingPreset("small", 1.0e-3, agglomerate_diameter=0.4e-3, plate_factor=3.0,
                                   unload_lift=0.05e-3)}


def _plates_tag(hardness, inputs):
    return "rigid" if inputs.plates == "rigid" else f"H{hardness / 1e9:g}"


@dataclass(frozen=True)
class CrushingInputs:
    """Inputs of one crushing (SI units; each field's spec gives its unit, range and meaning,
    :mod:`surfindent.models.inputs`); ValueError on bad values.

    The periods (``check_every``, ``control_every``, ``record_every``) and ``hold_steps``
    are in steps of the unscaled run: :meth:`steps` shortens them with ``density_scaling``,
    so that they stay the same in simulated time.
    """
    sand: str = SAND.field("GB", help="sand (Table 2): GB (1.54 mm grain) or AT (1.25 mm)", tag=lambda v, i: v,
                           always=True)
    grain_diameter: Optional[float] = number("mm", "initial grain diameter d0 (default: the sand's, GB 1.54 mm, AT "
                                                   "1.25 mm; an agglomerate of the small preset 0.4 mm)", 0.2, 10.0,
                                             optional=True,
                                             tag=lambda v, i: f"d{v * 1e3:g}",
                                             label=lambda v: f"d0 {v * 1e3:g} mm", added=True).field(None)
    preset: str = choice(sorted(PRESETS), "full (the sand's grain, breakage limit 0.1 mm, the paper's 1 cm plates) or "
                                          "small (a smoke test: a 0.4 mm agglomerate, or a sphere grain with a 1 mm "
                                          "limit, at most three breaks; plates 3 d0; minutes)", tag=lambda v, i: v,
                         always=True,
                         group="plates").field("full")
    plates: str = choice(PLATES, "rigid or indentable plates", group="plates").field("indentable")
    hardness: float = HARDNESS.field(2.5e9, help="hardness H of indentable plates", tag=_plates_tag, always=True,
                                     group="plates")
    wet: bool = flag("dry conditions: no bonds between fragments, and the dry steel-steel friction between the plates "
                     "(default: wet, fragments bonded where they touch, the paper's wet conditions)", name="dry",
                     invert=True, tag=lambda wet, i: "wet" if wet else "dry", always=True, group="plates").field(True)
    pressure: float = number("MPa", "nominal pressure to reach, over the plates' area or the grain's cross-section "
                                    "(--load-on)", 1.0, 1e5, hint="the pressure is typed in MPa (900, not 900e6)",
                             group="plates").field(900e6)
    load_on: str = choice(LOADS, "what the pressure acts on: the plates' area (the wheel-rail pressure, the plates "
                                 "carry it where they touch) or the grain's cross-section pi d0^2/4",
                          tag=lambda v, i: v, label=lambda v: f"load on the {v}").field("plates")
    plate_size: Optional[float] = number("mm", "side of each plate (default: the preset's)", 0.1, 100.0,
                                         hint="the plate side is typed in mm (10, not 0.01)", optional=True,
                                         tag=lambda v, i: f"plate{v * 1e3:g}", label=lambda v: f"plates {v * 1e3:g} mm",
                                         group="plates").field(None)
    sand_law: str = choice(SAND_LAWS, "sand-sand elasticity: hertz (the paper's Hertz-Mindlin) or linear (YADE's "
                                      "cohesive-frictional stiffness)", tag=lambda v, i: v,
                           label=lambda v: f"{v} sand law").field("hertz")
    grain: str = choice(GRAINS, "the grain: sphere (one sphere, split by the breakage law when overstressed) or "
                                "agglomerate (a dense pack of spheres of --subsphere-diameter joined by bonds of "
                                "--grain-bond-strength; it breaks by its bonds, no sphere splits)",
                        tag=lambda v, i: "agglo" if v == "agglomerate" else v, label=lambda v: f"{v} grain",
                        added=True, before="sphere").field("agglomerate")
    sand_contacts: str = choice(SAND_CONTACTS, "sand-sand contacts: plain (elastic, free rolling, no viscous "
                                               "damping) or damped (the sand's restitution e_n of Table 2, "
                                               "--rolling-resistance, a shear force that falls with its stiffness)",
                                tag=lambda v, i: v, label=lambda v: f"{v} sand contacts",
                                added=True, before="plain").field("damped")
    rolling_resistance: float = number("-", "rolling resistance eta of the damped sand-sand contacts (moment cap "
                                            "eta R_mean F_n) and, with --rolling-contacts all, of the sand-steel "
                                            "ones (eta R F_n); 0: free rolling", 0.0, 1.0,
                                       tag=lambda v, i: f"roll{v:g}",
                                       label=lambda v: f"rolling eta {v:g}", added=True,
                                       before=0.0).field(ROLLING_RESISTANCE)
    rolling_contacts: str = choice(ROLLING_CONTACTS, "the contacts that resist rolling with --rolling-resistance: "
                                                     "sand (sand-sand only; fragments roll freely on the plates) or "
                                                     "all (sand-sand and sand-steel, lever eta R of the fragment)",
                                   tag=lambda v, i: "rollsand" if v == "sand" and i.rolling_resistance else "",
                                   label=lambda v: f"rolling in {v} contacts", added=True,
                                   before="sand").field("all")
    subsphere_diameter: float = number("mm", "mean diameter of the agglomerate's spheres (+-20 %), before they are "
                                             "scaled to the grain's volume", 0.005, 10.0,
                                       hint="the diameter is typed in mm (0.08, not 8e-5)",
                                       tag=lambda v, i: f"sub{v * 1e6:g}um" if i.grain == "agglomerate" else "",
                                       label=lambda v: f"spheres {v * 1e6:g} um", added=True).field(80e-6)
    grain_bond_strength: float = number("MPa", "strength of the agglomerate's grain bonds (force: strength x the "
                                               "smaller radius^2, in tension and in shear)", 1.0, 1e6,
                                        hint="the bond strength is typed in MPa (1400, not 1.4e9)",
                                        tag=lambda v, i: f"bond{v / 1e6:g}" if i.grain == "agglomerate" else "",
                                        label=lambda v: f"grain bonds {v / 1e6:g} MPa",
                                        added=True).field(GRAIN_BOND_STRENGTH)
    grain_bond_gap: float = number("-", "the agglomerate's spheres closer than this times their radii's sum are "
                                        "bonded", 1.0, 1.5, cli=False, added=True).field(1.02)
    split: str = choice(PATTERNS, "fragments of a break: halves (two equal spheres, McDowell & de Bono 2013) or "
                                  "uneven (two pieces, volume fraction uniform in [f, 1-f], --split-min-fraction f)",
                        tag=lambda v, i: v, label=lambda v: f"{v} split").field(BreakageLaw.pattern)
    split_min_fraction: float = number("-", "smallest volume fraction of a piece of the uneven split", 1e-3,
                                       0.5).field(BreakageLaw.min_fraction)
    release_speed: float = number("m/s", "speed at which the overlapping fragments of a break push apart (0: they "
                                         "stay overlapped until their contact opens; a sphere grain's: an "
                                         "agglomerate releases nothing)", 0.0, 100.0).field(1.0)
    release_budget: str = choice(RELEASE_BUDGETS, "what pays the release: none (it runs at its speed and creates "
                                                  "energy) or breaks (it runs only while it has put back less than the "
                                                  "energy the breaks removed; the rest stays overlapped)",
                                 tag=lambda v, i: "" if v == "none" else f"paid-{v}",
                                 label=lambda v: f"release paid by the {v}", added=True).field("none")
    load_factor: float = number("-", "multiplies the target load (1: the nominal pressure)", 1e-3, 100.0,
                                tag=lambda v, i: f"load{v:g}", label=lambda v: f"load x {v:g}",
                                group="plates").field(1.0)
    rs: float = RS.field(CHOSEN_GRID[0], group="plates")
    ov: float = OV.field(CHOSEN_GRID[1], group="plates")
    approach_speed: float = number("m/s", "speed of the top plate far from the target load", 1e-6, 100.0,
                                   label=lambda v: f"approach {v:g} m/s").field(0.5)
    hold_steps: int = integer("steps held at the target load before the run ends", unit="steps").field(20000)
    unload: bool = flag("no unloading test (default: after the hold the top plate is lifted --unload-lift at the "
                        "approach speed and the scene rests hold_steps steps; the largest cluster of fragments joined "
                        "by intact bonds is measured; then the loaded scene is put back)", name="no-unload",
                        invert=True, added=True).field(True)
    unload_lift: Optional[float] = number("mm", "lift of the top plate in the unloading test (default: the preset's, "
                                                "full 0.5 mm, small 0.05 mm)", 0.01, 10.0, optional=True,
                                          hint="the lift is typed in mm (0.5, not 5e-4)",
                                          added=True).field(None)
    cohesion: float = number("MPa", "bond strength of wet sand-sand contacts (force: cohesion x smaller radius^2)",
                             0.0, 1e4, hint="the bond strength is typed in MPa").field(WET_BOND_STRENGTH)
    damping: float = number("-", "NewtonIntegrator's numerical damping, below 1 (0 needs --sand-contacts damped: "
                                 "plain contacts create energy without it, docs/model.md §6.4)", 0.0, 1.0,
                            tag=lambda v, i: f"damp{v:g}").field(0.0)
    # GlobalStiffnessTimeStepper's estimate ignores the contacts' viscous damping: at 0.5 the small preset
    # dissipated 1.04 J in an instability, at 0.25 0.0014 J, as at 0.1 (docs/validation.md)
    dt_safety: float = DT_SAFETY.field(0.25, help="of the time stepper", cli=False)
    check_every: int = integer("period of the breakage check", unit="steps", cli=False).field(100)
    control_every: int = integer("period of the plate control", unit="steps", cli=False).field(10)
    record_every: int = integer("period of the records", unit="steps", cli=False).field(100)
    seed: int = SEED.field(1, help="seed of the grains' and fragments' strengths and of the agglomerate's pack",
                           label=lambda v: f"seed {v}")
    sigma_ref: float = number("MPa", "characteristic strength at d_ref (inf: unbreakable)", 0.01, float("inf"),
                              cli=False).field(BreakageLaw.sigma_ref)
    d_ref: float = number("mm", "reference diameter of the strength", 1e-3, 100.0,
                          cli=False).field(BreakageLaw.d_ref)
    weibull_m: float = number("-", "Weibull modulus m", 0.1, 100.0, cli=False).field(BreakageLaw.weibull_m)
    motion: str = MOTION.field(DEFAULT_MOTION, group="plates")
    implementation: str = IMPLEMENTATION.field("cpp", group="plates")
    grid_convention: str = GRID_CONVENTION.field("tiling", group="plates")
    symmetric: bool = flag("both plates close, each at half the speed (a loading symmetric about the mid-plane); "
                           "False: the bottom plate stays, the top one moves", cli=False).field(False)
    max_steps: int = integer("steps at most", unit="steps", cli=False).field(50_000_000)
    density_scaling: float = number("-", "multiplies the sand's density (mass scaling, a device of quasi-static "
                                         "DEM; 1: real masses): the time step grows by its square root while the "
                                         "plates keep their speed, so the inertial number grows by the same factor",
                                    1.0, 1e4, tag=lambda v, i: f"mass{v:g}",
                                    label=lambda v: f"density x {v:g}").field(1.0)

    DERIVED = ("diameter", "target_force", "plate_side", "loaded_area", "d_limit")

    def __post_init__(self):
        check(self, "crushing")
        if self.damping >= 1:
            raise ValueError("crushing: damping must be below 1")
        if self.rolling_resistance and self.sand_contacts != "damped":
            raise ValueError("crushing: --rolling-resistance needs --sand-contacts damped (with plain contacts give "
                             "--rolling-resistance 0)")
        if self.plate_size is not None and not self.plate_size > self.diameter:
            raise ValueError(f"crushing: plate_size must be larger than the grain ({self.diameter * 1e3:g} mm), "
                             f"got {self.plate_size * 1e3:g} mm")
        try:
            self.breakage_law()        # the strength and the fragment pattern, checked where they are defined
        except ValueError as e:
            raise ValueError(f"crushing: {e}") from None
        if self.grain == "agglomerate" and self.subsphere_diameter > self.diameter / 3:
            raise ValueError(f"crushing: subsphere_diameter must be at most a third of the grain "
                             f"({self.diameter * 1e3 / 3:.4g} mm), got {self.subsphere_diameter * 1e3:g} mm")
        self.grid_spec()         # refuses a grid too large to build, before anything is allocated

    def steps(self, n: int) -> int:
        """A period of n steps of the unscaled run, in steps of this one: n / sqrt(density_scaling),
        rounded, at least 1.

        Parameters
        ----------
        n : int

        Returns
        -------
        int
        """
        return max(1, round(n / math.sqrt(self.density_scaling)))

    @property
    def diameter(self) -> float:
        """Initial grain diameter d0 [m]: ``grain_diameter``, or the preset's for an agglomerate (small: 0.4 mm), or
        the sand's."""
        if self.grain_diameter is not None:
            return self.grain_diameter
        preset = PRESETS[self.preset].agglomerate_diameter
        return preset if self.grain == "agglomerate" and preset is not None else GRAIN_DIAMETERS[self.sand]

    @property
    def plates_resist_rolling(self) -> bool:
        """Whether the sand-steel contacts resist rolling (``rolling_contacts`` all, ``rolling_resistance`` > 0): the
        scene then has the plugin's Law2_ScGeom_MindlinPhys_SandSteel, and a shearing from it keeps it."""
        return self.rolling_contacts == "all" and self.rolling_resistance > 0

    @property
    def lift(self) -> float:
        """The unloading test's lift of the top plate [m]: ``unload_lift``, or the preset's (full 0.5 mm, small
        0.05 mm)."""
        return self.unload_lift if self.unload_lift is not None else PRESETS[self.preset].unload_lift

    @property
    def grain_release_speed(self) -> float:
        """The speed the rest overlaps are released at [m/s]: ``release_speed`` for a sphere grain, 0 for an
        agglomerate (nothing starts overlapped: its bonds are made forceless at their distance, every later contact
        is found as it starts; a release would pull the bonds across their gaps)."""
        return self.release_speed if self.grain == "sphere" else 0.0

    @property
    def d_limit(self) -> float:
        """Breakage limit [m]: fragments of smaller diameter never break (the preset's)."""
        return PRESETS[self.preset].d_limit

    @property
    def loaded_area(self) -> float:
        """The area the nominal pressure acts on [m²]: the plates' side² or pi d0² / 4 (``load_on``)."""
        return self.plate_side**2 if self.load_on == "plates" else math.pi * self.diameter**2 / 4.0

    @property
    def target_force(self) -> float:
        """Load to reach: load_factor x pressure x :attr:`loaded_area` [N]."""
        return self.load_factor * self.pressure * self.loaded_area

    @property
    def plate_side(self) -> float:
        """Side of each plate [m]: ``plate_size``, or the preset's."""
        if self.plate_size is not None:
            return self.plate_size
        preset = PRESETS[self.preset]
        return preset.plate_size if preset.plate_size is not None else preset.plate_factor * self.diameter

    def grid_spec(self, top_z: float = 0.0, facing: str = "up") -> GridSpec:
        """One plate's grid (both are alike): square, centred on the grain's axis.

        Parameters
        ----------
        top_z : float, optional
            Height of the free face [m].
        facing : str, optional
            "up" (bottom plate) or "down" (top plate).

        Returns
        -------
        GridSpec
        """
        size = self.plate_side
        return GridSpec(rs=self.rs, ov=self.ov, L=size, W=size, x0=-size / 2, y0=-size / 2, top_z=top_z,
                        facing=facing, convention=self.grid_convention)

    def breakage_law(self) -> BreakageLaw:
        """The strength and limit of the grains.

        Returns
        -------
        BreakageLaw
        """
        return BreakageLaw(self.sigma_ref, self.d_ref, self.weibull_m, PRESETS[self.preset].d_limit,
                           self.split, self.split_min_fraction)


@dataclass
class CrushingScene:
    """Body ids and handles of a built crushing scene (``grain_ids`` empty: the plates alone; one sphere, or an
    agglomerate's spheres and its ``grain_bonds``)."""
    grain_ids: list
    bottom_ids: list
    top_ids: list
    area_per_sphere: float
    bottom: Surface
    top: Surface
    grain_material: object
    steel_material: object
    grain_bonds: Optional[agglomerate.GrainBonds] = None


def build(inputs: CrushingInputs, with_grain: bool = True) -> CrushingScene:
    """Reset YADE's scene; build both plates, the grain and the engines.

    Parameters
    ----------
    inputs : CrushingInputs
    with_grain : bool, optional
        False: the plates alone, the top one's free face just above the bottom one's (the
        shearing's unsanded reference); ``grain_ids`` is then empty.

    Returns
    -------
    CrushingScene
    """
    from yade import O, utils
    O.resetThisScene()
    sand = replace(SANDS[inputs.sand], density=SANDS[inputs.sand].density * inputs.density_scaling)
    steel, grain_mat = frict_mat(STEEL), sand_mat(sand, inputs.cohesion if inputs.wet else 0.0)
    O.materials.append([steel, grain_mat])
    d0 = inputs.diameter
    gap = 1e-6 * d0
    pack = None
    if with_grain and inputs.grain == "agglomerate":
        pack = agglomerate.dense_pack(d0, inputs.subsphere_diameter, inputs.seed, inputs.grain_bond_gap)
    height = 2 * agglomerate.envelope_radius(*pack) if pack is not None else d0     # the grain's, before loading
    bottom_spec = inputs.grid_spec()
    top_spec = inputs.grid_spec(top_z=(height if with_grain else 0.0) + 2 * gap, facing="down")
    bottom_ids, props = add_grid(bottom_spec, material=steel, mask=masks.GRID)
    top_ids, _ = add_grid(top_spec, material=steel, mask=masks.GRID_TOP)
    a_s = scene_area_per_sphere(bottom_spec, props)
    if pack is not None:
        grain_ids = add_grains(pack[0] + (0.0, 0.0, height / 2 + gap), pack[1], grain_mat)
    else:
        grain_ids = add_grains([(0.0, 0.0, d0 / 2 + gap)], [d0 / 2], grain_mat) if with_grain else []
    hardness = inputs.hardness if inputs.plates == "indentable" else RIGID_HARDNESS
    rule = dict(implementation=inputs.implementation, motion=inputs.motion)
    bottom = Surface(bottom_ids, hardness, a_s, BOTTOM, label="bottom", **rule)
    top = Surface(top_ids, hardness, a_s, TOP, label="top", **rule)
    # YADE's P-wave step of every sphere: the steel grid's spheres set it, although they are
    # not integrated; it bounds the time stepper, and grows with the sand's masses like the
    # steps it bounds
    dt_max = utils.PWaveTimeStep() * math.sqrt(inputs.density_scaling)
    O.trackEnergy = True          # the energy books (surfindent.dem.energy)
    O.engines = sand_engines([bottom.engine, top.engine], restitution=sand.restitution, damping=inputs.damping,
                             steel_id=steel.id, steel_friction=STEEL_STEEL_FRICTION[inputs.wet],
                             hertz=inputs.sand_law == "hertz", release_speed=inputs.grain_release_speed,
                             verlet_dist=VERLET_FRACTION * inputs.breakage_law().d_limit,
                             time_stepper=time_stepper(inputs.dt_safety, dt_max),
                             sand_contacts=inputs.sand_contacts, rolling_resistance=inputs.rolling_resistance,
                             steel_rolling=inputs.plates_resist_rolling)
    O.dt = inputs.dt_safety * dt_max
    bonds = None
    if pack is not None:
        bonds = agglomerate.GrainBonds.create(grain_ids, *pack, inputs.grain_bond_strength, inputs.grain_bond_gap)
    return CrushingScene(grain_ids, bottom_ids, top_ids, a_s, bottom, top, grain_mat, steel, bonds)


def earlier_model_options() -> list:
    """The command-line options of :data:`EARLIER_MODEL` (``--grain sphere --sand-contacts plain ...``).

    Returns
    -------
    list of str
    """
    fields = specs(CrushingInputs)

    def typed(k, v):        # in the option's unit (the cohesion is typed in MPa)
        return f"{v / fields[k].quantity.factor:g}" if isinstance(v, float) else str(v)
    return [w for k, v in EARLIER_MODEL.items() for w in (f"--{option_name(k, fields[k])}", typed(k, v))]


def inputs_dict(inputs: CrushingInputs) -> dict:
    """The inputs as a run file stores them, with the derived diameter, target load, plate size and limit.

    Returns
    -------
    dict
    """
    return to_flat(inputs, CrushingInputs.DERIVED)


def inputs_from_dict(d: dict) -> CrushingInputs:
    """The inputs of a run file (:func:`inputs_dict`, as :func:`surfindent.io.readers.read_run` gives them back).

    Returns
    -------
    CrushingInputs

    Raises
    ------
    ValueError
        For another scenario's file.
    """
    return from_flat(CrushingInputs, d, "crushing")
