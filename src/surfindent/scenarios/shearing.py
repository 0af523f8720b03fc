"""Shearing of the crushed sand between the plates: the traction of a sanded contact (after Suhr et al. 2025).

The second phase of the authors' High-Pressure Torsion simulations (Suhr, Skipper, Lewis, Six 2025,
*Lubricants* 13(7):314): the final state of a crushing (:mod:`surfindent.scenarios.crushing`, written
with ``--final-state``) is read back, the normal load held by the crushing's servo, and the top plate
moved along x at ``slip_speed`` for ``slip_distance``; the bottom plate stays. Without a crushing
(``source`` None) the plates alone are first pressed together to the same load (phase ``load``), then
slid: the unsanded reference, the rough grids' own friction.

Before the slip, the contact friction is set: steel-steel contacts get ``mu_steel_steel`` and sand-steel
contacts ``mu_sand_steel`` (existing contacts, and new ones through a :yref:`MatchMaker` of the
Hertz-Mindlin functor); sand-sand contacts keep the sand's. With ``rolling_resistance`` eta > 0 the
sand-steel contacts also resist rolling (:meth:`Shearing._set_rolling`: YADE's moment law of
Hertz-Mindlin), on a crushed state whose sand-steel contacts roll freely (by default they do, as in the
paper, whose Hertz-Mindlin contacts carry no moment). A state crushed with ``--rolling-contacts all`` (the
crushing's default since 2026-12-25) keeps its contacts' rolling resistance, sand-sand and sand-steel, through
the shearing, unless ``free_rolling`` sets it to 0 in every contact (the reference that measures what it does).
Both plates take the flow rule ``rule`` (``original``: Capozza & Hanley's, with lateral flow, so a plate
can plough; ``adapted``: the paper's, normal flow only). Fragments still above the breakage limit break
as in the crushing.

Sign conventions: slip = x displacement of the top plate since the slip began [m] (> 0); normal load =
the top plate's inward (z) load [N] (> 0 pressed); tangential load = the x force the contacts put on the
top plate, sign reversed (> 0: it resists the slip) [N]; traction = tangential / normal load [-]. Load
shares are of the top plate's loads, by the kind of contact that carries them (sand-steel, steel-steel);
they add up to 1.

Recorded every ``record_every`` steps (:data:`RECORDED`); at the end each plate's depth map before and
after, the fragments, and :meth:`Shearing.measures`."""
import math
from dataclasses import asdict, dataclass
from typing import Optional

import numpy as np

from ..dem import agglomerate, checkpoint, hooks
from ..dem.contacts import normal_stiffness, plate_forces
from ..dem.engines import find_engine
from ..dem.run_loop import CheckpointedRun, Hook, append_record
from ..errors import UserError
from ..io import checkpoint_files
from ..io.hdf5 import RunResult
from ..models.flow_rule import DEFAULT_LATERAL_COEFFICIENT
from ..models.inputs import check, flag, from_flat, integer, key_of, nested, number, to_flat, units_of
from ..models.materials import STEEL_STEEL_FRICTION
from ..models.shared_inputs import LATERAL_COEFFICIENT, RULE
from .crushing import BOND_UPDATE_RECORDS, HOLD_BAND, Crushing, off_plates
from .crushing_scene import CrushingInputs, build

RECORDED = ("iteration", "time", "slip", "gap", "normal_load", "tangential_load", "traction",
            "normal_sand_steel", "normal_steel_steel", "tangential_sand_steel", "tangential_steel_steel",
            "steel_contacts", "sand_contacts", "iv_bottom", "iv_top", "depth_bottom", "depth_top", "n_fragments",
            "n_breaks", "dt", "fragment_drift", "fragment_spin")
UNITS = dict(iteration="-", time="s", slip="m", gap="m", normal_load="N", tangential_load="N", traction="-",
             normal_sand_steel="N", normal_steel_steel="N", tangential_sand_steel="N", tangential_steel_steel="N",
             steel_contacts="-", sand_contacts="-", iv_bottom="m^3", iv_top="m^3", depth_bottom="m",
             depth_top="m", n_fragments="-", n_breaks="-", dt="s", fragment_drift="-", fragment_spin="-")
MU_STEEL_STEEL = STEEL_STEEL_FRICTION   # steel-steel friction when not given (models.materials)
MU_SAND_STEEL = 0.4           # Table 2's steel value, the sand-steel friction of the crushing
ROLLING_STIFFNESS_FACTOR = 2.25   # k_r = 2.25 k_n (eta R_mean)^2: Ai et al. 2011's (Powder Technol. 206:269) type C
STEADY_FROM = 0.5             # the steady measures: over whole grid periods in the last half of the slip
STEADY_DRIFT = 0.05           # steady: the traction drifts less than this share of its mean over that window
LOAD_TOLERANCE = 0.05         # a run whose mean normal load over that window is farther off its target failed
SERVO_SPEED_RATIO = 5.0       # the servo's top speed, in slip (or approach) speeds
STIFFNESS_EVERY = 100         # steps between the servo's looks at the top plate's contact stiffness


@dataclass(frozen=True)
class ShearInputs:
    """Inputs of one shearing (SI units; each field's spec gives its unit, range and meaning,
    :mod:`surfindent.models.inputs`); ValueError on bad values."""
    crushing: CrushingInputs = nested("the crushing whose final state is sheared (its plates, load and sand); for "
                                      "the unsanded reference, the plates and load only")
    sanded: bool = flag("False: the unsanded reference (the plates alone)", cli=False).field(True)
    rule: str = RULE.field("original", help="flow rule of both plates during the slip: original (Capozza & "
                                            "Hanley's, lateral flow, so a plate can plough) or adapted (the paper's, "
                                            "normal flow only)", tag=lambda v, i: v)
    mu_sand_steel: float = number("-", "friction coefficient of sand-steel contacts (Table 2's steel value, as in "
                                       "the crushing)", 0.0, 10.0, tag=lambda v, i: f"mus{v:g}").field(MU_SAND_STEEL)
    mu_steel_steel: Optional[float] = number(
        "-", f"friction coefficient of steel-steel contacts (default: {MU_STEEL_STEEL[True]:g} wet, low adhesion, "
             f"{MU_STEEL_STEEL[False]:g} dry: Suhr et al. 2024, Sec. 1)", 0.0, 10.0, optional=True,
        tag=lambda v, i: f"mu{v:g}").field(None)
    rolling_resistance: float = number("-", "eta of the sand-steel contacts' rolling resistance: the rolling moment "
                                            "is at most eta R_mean F_n, R_mean the mean of the two radii (YADE's "
                                            "Hertz-Mindlin moment law; 0: none, as in the paper)", 0.0, 1.0,
                                       tag=lambda v, i: f"roll{v:g}", added=True).field(0.0)
    free_rolling: bool = flag("every contact rolls freely during the slip: the crushed state's rolling resistance "
                              "(its crushing's eta, sand-sand and sand-steel, kept by default) set to 0 in the "
                              "contacts it has and those it makes; the reference for what rolling resistance does to "
                              "the traction", tag=lambda v, i: "freeroll" if v else "", label=lambda v: "free rolling",
                              added=True).field(False)
    slip_speed: float = number("m/s", "speed of the top plate along x", 1e-4, 100.0,
                               tag=lambda v, i: f"v{v:g}").field(1.0)
    slip_distance: float = number("mm", "distance the top plate slides", 1e-3, 100.0,
                                  hint="the slip is typed in mm (0.6, not 6e-4)").field(0.6e-3)
    lateral_coefficient: float = LATERAL_COEFFICIENT.field(DEFAULT_LATERAL_COEFFICIENT)
    control_every: int = integer("period of the plate control", unit="steps", cli=False).field(10)
    record_every: int = integer("period of the records", unit="steps", cli=False).field(200)
    hold_steps: int = integer("the unsanded reference: steps held at the load before the slip", unit="steps",
                              cli=False).field(5000)
    servo_steps: int = integer("period of the servo's own oscillation, in time steps (Shearing._servo): the normal "
                               "load follows its target over a few such periods", unit="steps", cli=False).field(100)

    def __post_init__(self):
        check(self, "shear")
        if not (self.sanded or self.rolling_resistance == 0):
            raise ValueError("shear: rolling_resistance needs sand (a sanded run)")
        if self.free_rolling and not self.sanded:
            raise ValueError("shear: free_rolling needs sand (a sanded run)")
        if self.free_rolling and not self.crushing.rolling_resistance > 0:
            raise ValueError("shear: free_rolling needs a crushed state whose contacts resist rolling (its crushing's "
                             "--rolling-resistance > 0); this one's fragments roll freely already")
        if self.free_rolling and self.rolling_resistance:
            raise ValueError("shear: free_rolling and rolling_resistance > 0 contradict each other; give one")
        if self.rolling_resistance and self.crushing.plates_resist_rolling:
            raise ValueError(f"shear: the crushed state's sand-steel contacts already resist rolling (eta "
                             f"{self.crushing.rolling_resistance:g}, its crushing's --rolling-resistance, kept through "
                             f"the shearing); --rolling-resistance applies to states whose fragments roll freely on "
                             f"the plates")

    @property
    def steel_friction(self) -> float:
        """The steel-steel friction coefficient in use [-]."""
        return MU_STEEL_STEEL[self.crushing.wet] if self.mu_steel_steel is None else self.mu_steel_steel

    @property
    def target_force(self) -> float:
        """The normal load held [N]: the crushing's target load."""
        return self.crushing.target_force


CRUSHING_PREFIX = "crushing_"     # the crushing's inputs among a shearing's flat ones (the field's name and _)


def inputs_dict(inputs: ShearInputs) -> dict:
    """The inputs as a flat dict: the shearing's own (the steel-steel friction in use), and the crushing's
    prefixed ``crushing_``."""
    return dict(to_flat(inputs, ("target_force",)), mu_steel_steel=inputs.steel_friction)


def inputs_from_flat(d: dict) -> ShearInputs:
    """The inputs of a shearing's run file (:func:`inputs_dict`, as a run file gives them back)."""
    return from_flat(ShearInputs, d, "shear")


def crushing_inputs_of(d: dict) -> CrushingInputs:
    """The crushing's inputs in a shearing's flat inputs (:func:`inputs_dict`, as a run file gives them back)."""
    return inputs_from_flat(d).crushing


def peak_traction(slip: np.ndarray, traction: np.ndarray, window: float) -> float:
    """The largest mean traction [-] over a ``window`` of slip [m], the grid's period along the slip (its
    neighbour spacing); ``slip`` [m] at each record, increasing. The records' own scatter is the grid's
    roughness and the contacts' vibration, not a peak. NaN without records; the mean of all when the slip is
    shorter than the window."""
    slip, traction = np.asarray(slip, dtype=float), np.asarray(traction, dtype=float)
    if len(slip) == 0:
        return math.nan
    if slip[-1] - slip[0] <= window:
        return float(np.mean(traction))
    ends = np.searchsorted(slip, slip + window, side="left")        # the windows [s, s + window)
    sums = np.concatenate([[0.0], np.cumsum(traction)])
    full = slip + window <= slip[-1]
    means = (sums[ends] - sums[np.arange(len(slip))]) / (ends - np.arange(len(slip)))
    return float(np.max(means[full]))


def traction_drift(slip: np.ndarray, traction: np.ndarray) -> float:
    """How far the traction moves over a window of records [-]: |mean over its second half of slip - mean over its
    first half| / |mean over all|; NaN with fewer than two records or a mean of 0."""
    slip, traction = np.asarray(slip, dtype=float), np.asarray(traction, dtype=float)
    if len(slip) < 2:
        return math.nan
    second = slip >= (slip[0] + slip[-1]) / 2
    whole = float(np.mean(traction))
    if not second.any() or second.all() or whole == 0:
        return math.nan
    return abs(float(np.mean(traction[second]) - np.mean(traction[~second]))) / abs(whole)


def period_means(slip: np.ndarray, traction: np.ndarray, period: float) -> np.ndarray:
    """The mean traction [-] over each whole grid ``period`` of slip [m] (its neighbour spacing): [0, p),
    [p, 2p), ... (a last, unfinished period left out; NaN for a period without records); ``slip`` [m] at
    each record, increasing (records taken at equal steps). The steady traction is the mean of the last
    ones (:func:`steady_start`); how little they differ from each other tells how far the traction still
    depends on the slip."""
    slip, traction = np.asarray(slip, dtype=float), np.asarray(traction, dtype=float)
    whole = math.floor(slip[-1] / period + 1e-9) if len(slip) else 0
    ends = np.searchsorted(slip, np.arange(whole + 1) * period * (1 - 1e-12), side="left")
    return np.array([np.mean(traction[a:b]) if b > a else math.nan for a, b in zip(ends[:-1], ends[1:])])


def load_share(part: np.ndarray, whole: np.ndarray, where: np.ndarray) -> float:
    """The share [-] of a load carried by one kind of contact over the records ``where`` (bool): the ratio of
    the sums of ``part`` (the kind's load [N]) and ``whole`` (the whole load [N]), not the mean of the
    records' ratios, which a load crossing zero makes meaningless (the tangential load of aligned plates
    does, twice a grid period). NaN without records or with a whole load summing to 0."""
    total = float(np.sum(np.asarray(whole)[where]))
    return float(np.sum(np.asarray(part)[where])) / total if total != 0 else math.nan


def steady_start(slip: float, period: float) -> float:
    """Where the steady part of a slip starts [m]: slip - k period with k = floor(STEADY_FROM slip / period),
    at least one period (0 when the slip is shorter than one); ``slip`` the slip reached [m], ``period`` the
    grid's period along the slip [m] (its neighbour spacing).

    Both plates are the same grid, aligned, so their spheres pass over each other in step and the
    steel-steel contacts' normals tilt back and forth with the grid's period along the slip (their forces
    push the plate forward past a crest, hold it back before one): a mean over whole periods leaves out that
    conservative part."""
    k = max(1, math.floor(STEADY_FROM * slip / period + 1e-9))
    return max(0.0, slip - k * period)


@dataclass(frozen=True)
class ShearMeasures:
    """The traction and the load shares over the slip (file attributes). The steady part: whole grid periods
    in the last half of the slip (:func:`steady_start`); the shares are means over it of the share of the
    normal and of the tangential load carried by sand-steel contacts (the rest by steel-steel ones)."""
    traction_peak: float                # the largest mean over one grid period of slip (peak_traction) [-]
    traction_steady: float              # the mean over the steady part [-]
    sand_steel_normal_share: float      # [-]
    sand_steel_tangential_share: float  # [-]
    plates_touch: bool                  # at the end
    slip: float                         # [m]
    normal_load_mean: float             # over the steady part (the servo follows the start's transient before it) [N]
    normal_load_error_max: float        # largest relative deviation of a steady record from the target [-]
    breaks_during_shear: int
    fragments_off_plates_before: int
    fragments_off_plates_after: int
    max_depth_bottom: float             # [m]
    max_depth_top: float                # [m]
    iv_bottom: float                    # [m³]
    iv_top: float                       # [m³]
    rolling_stiffness: float            # [N m/rad] (Shearing._set_rolling; 0 without rolling resistance)
    rolling_step_ratio: float           # [-] (as rolling_stiffness)
    traction_drift: float               # |mean of the steady part's second half - first half's| / mean [-]
    steady: bool                        # traction_drift < STEADY_DRIFT: the steady traction means something


class Shearing(CheckpointedRun):
    """One shearing run (module doc).

    ``source``: the crushing's final-state folder (``<run>.final``), which must hold the state of
    ``inputs.crushing``; None for the unsanded reference. ``checkpoint_dir``, ``checkpoint_every``,
    ``progress``, ``progress_every_s`` as :class:`~surfindent.scenarios.crushing.Crushing`; ``source_run``:
    the crushing's run file, named in the shearing's file (``source``). ValueError: a source for an unsanded
    run or none for a sanded one; a source without a final state. UserError: a final state of another
    crushing (its key differs: other inputs, or another YADE or plugin version wrote it)."""

    def __init__(self, inputs: ShearInputs, source: Optional[str], checkpoint_dir: str = None,
                 checkpoint_every: int = 20_000, progress=None, progress_every_s: float = 30.0, source_run: str = ""):
        super().__init__("shearing", checkpoint_dir, checkpoint_every, progress, progress_every_s,
                         max_steps=inputs.crushing.max_steps)
        if (source is not None) != inputs.sanded:
            raise ValueError("shear: a sanded run starts from a crushing's final state, the unsanded one from none")
        self.inputs, self.source, self.source_run = inputs, source, source_run
        self.rec = {k: [] for k in RECORDED}
        self.crushing = Crushing(inputs.crushing)
        self.final = None
        if source is not None:
            try:
                self.final = checkpoint_files.latest(source, self.crushing.key())
            except checkpoint_files.ForeignCheckpoint:
                import yade.config
                raise UserError(f"shear: {source} is the final state of another crushing than its run file's inputs "
                                f"give here (or another YADE or plugin version wrote it; this is YADE "
                                f"{yade.config.version}): run that crushing here with --final-state") from None
            if self.final is None:
                raise ValueError(f"shear: {source} holds no final state of a crushing")

    # -- the run's parts (surfindent.dem.run_loop)
    def key(self) -> dict:
        """The shearing's inputs (:func:`~surfindent.models.inputs.key_of`: the steel-steel friction in use), the
        crushing's key and the step of its final state."""
        inputs = dict(key_of(self.inputs, ("target_force",)), mu_steel_steel=self.inputs.steel_friction)
        return dict(inputs, crushing_key=self.crushing.key(),
                    source_step=None if self.final is None else self.final.iteration, what="shearing")

    def setup(self, resuming: bool) -> None:
        """The crushing's scene and handles: its final state read back, or the plates alone."""
        from yade import O
        c = self.crushing
        if self.final is None:
            c.sc = build(self.inputs.crushing, with_grain=False)
            c.breaker = None
        else:
            c.setup(resuming=True)
            checkpoint.load(self.final.scene_file)
            c.resume(self.final)
            for s in c.surfaces():
                s.reattach()
                s.restore(self.final.state.get("surfaces", {}).get(s.label, {}))
            c.after_load()
            # the crushing's own control and records stop; its breakage check becomes the shearing's
            O.engines = [e for e in O.engines if not getattr(e, "label", "").startswith("crushing_")]
        self.sc = c.sc

    def start(self) -> None:
        """Depth maps before, the friction; the slip starts (or the loading, unsanded)."""
        from yade import O
        self._update_bonds()
        self.state = dict(phase="slip" if self.inputs.sanded else "load", hold_start=None, done=False, wall_s=0.0,
                          x0=None, breaks_before=self.n_breaks(), off_before=self.fragments_off_plates(),
                          depth_before={"bottom": self.sc.bottom.plastic_disp.tolist(),
                                        "top": self.sc.top.plastic_disp.tolist()})
        self._set_friction()
        if self.inputs.free_rolling:
            self._free_rolling()
        self._set_rolling()
        if self.state["phase"] == "slip":
            self.state["x0"] = O.bodies[self.sc.top_ids[0]].state.pos[0]
        self._set_speed(0.0)

    def resume(self, saved: checkpoint_files.Checkpoint) -> None:
        """Records, state and the breakage's state."""
        self.rec, self.state = saved.records, saved.state
        if self.crushing.breaker is not None:
            self.crushing.breaker.load_state_dict(saved.snapshots["breakage"])
        if "grain_bonds" in saved.snapshots:
            self.crushing.sc.grain_bonds = agglomerate.GrainBonds.from_state_dict(saved.snapshots["grain_bonds"])

    def hooks(self) -> list:
        """Plate control, breakage check (sanded), records."""
        out = [Hook("shear_control", self._control, self.inputs.control_every),
               Hook("shear_record", self._record, self.inputs.record_every)]
        if self.crushing.breaker is not None:
            out.insert(1, Hook("shear_breakage", self.crushing.break_overstressed, self.inputs.crushing.check_every))
        return out

    def surfaces(self) -> list:
        """Both plates' surfaces."""
        return [self.sc.bottom, self.sc.top]

    def after_load(self) -> None:
        """The crushing's materials, from the scene; both plates' flow rule (the reference rule's is not in the
        scene file)."""
        if self.crushing.breaker is not None:
            self.crushing.after_load()
        for s in (self.sc.bottom, self.sc.top):
            s.use_rule(self.inputs.rule, self.inputs.lateral_coefficient)

    def checkpoint_records(self) -> tuple:
        """The records, and the breakage's state (an agglomerate's bonds too)."""
        return self.rec, {} if self.crushing.breaker is None else self.crushing.snapshots()

    def report(self, timing: dict) -> None:
        """Progress: slip, traction, normal load, phase; the time left of the slip."""
        slip = self.slip()
        rate = timing["steps_per_s"]
        from yade import O
        left = (self.inputs.slip_distance - slip) / self.inputs.slip_speed / O.dt / rate if rate > 0 else math.nan
        self.progress(dict(iteration=timing["iteration"], slip=slip, load=self.load(),
                           fraction=self.load() / self.inputs.crushing.target_force,
                           traction=self.rec["traction"][-1] if self.rec["traction"] else math.nan,
                           steps_per_s=rate, elapsed_s=timing["elapsed_s"], phase=self.state["phase"],
                           left_s=left if self.state["phase"] == "slip" else math.nan))

    # -- state
    def load(self) -> float:
        """Normal load on the top plate now [N]."""
        return float(np.sum(self.sc.top.load))

    def slip(self) -> float:
        """x displacement of the top plate since the slip began [m] (0 before)."""
        from yade import O
        x0 = self.state.get("x0")
        return 0.0 if x0 is None else O.bodies[self.sc.top_ids[0]].state.pos[0] - x0

    def grain_ids(self) -> list:
        """The fragments (none unsanded)."""
        return [] if self.crushing.breaker is None else self.crushing.grain_ids()

    def n_breaks(self) -> int:
        """Breaks so far, the crushing's included: breakage events, or an agglomerate's broken grain bonds as of
        their last update (:meth:`_update_bonds`)."""
        return 0 if self.crushing.breaker is None else self.crushing.breaks()

    def _update_bonds(self) -> None:
        """Mark an agglomerate's grain bonds broken since the last call (:meth:`GrainBonds.update
        <surfindent.dem.agglomerate.GrainBonds.update>`)."""
        if self.crushing.breaker is not None and self.crushing.sc.grain_bonds is not None:
            self.crushing.sc.grain_bonds.update()

    def n_fragments(self) -> int:
        """Fragments now (:meth:`Crushing.fragment_count <surfindent.scenarios.crushing.Crushing.fragment_count>`;
        none unsanded)."""
        return 0 if self.crushing.breaker is None else self.crushing.fragment_count()

    def fragments_off_plates(self) -> int:
        """Fragments whose centres lie beyond the bottom plate's edges less one grid sphere (squeezed out of the
        contact; the bottom plate stays put)."""
        from yade import O
        return off_plates([tuple(O.bodies[i].state.pos) for i in self.grain_ids()], self.inputs.crushing)

    # -- control
    @property
    def servo_speed(self) -> float:
        """The servo's top normal speed [m/s]: :data:`SERVO_SPEED_RATIO` times the crushing's approach speed or
        the slip speed, the faster (the plate rides over the grid's bumps at about the slip speed times their
        slope)."""
        return SERVO_SPEED_RATIO * max(self.inputs.crushing.approach_speed, self.inputs.slip_speed)

    def _servo(self, excess: float) -> float:
        """The top plate's new downward speed [m/s], that of a damped mass pressed by the target load.

        The plate moves as a body of mass M under the target load, its contacts' load and a damper c
        (:class:`ShearInputs`' ``servo_steps``): dw/dt = (excess - c w) / M with excess = target - load [N],
        M = k (T / 2 pi)² and c = 2 sqrt(k M) (critical), k the contacts' normal stiffness
        (:func:`~surfindent.dem.contacts.normal_stiffness`, every :data:`STIFFNESS_EVERY` steps) and
        T = ``servo_steps`` time steps; integrated implicitly in the damper over the control period, at most
        :attr:`servo_speed`. The load the contacts carry is then the target on average, whatever the stiffness
        does (a plate that ploughs or yields only takes longer to follow), as a wheel's dead load is carried on
        average by the rail."""
        from yade import O
        if O.iter >= self.state.get("stiffness_at", -STIFFNESS_EVERY) + STIFFNESS_EVERY:
            self.state.update(stiffness=normal_stiffness(self.sc.top_ids), stiffness_at=O.iter)
        k, w, top = self.state["stiffness"], self.state.get("w", 0.0), self.servo_speed
        if k <= 0:                                   # no contact: close at the top speed
            w = math.copysign(top, excess)
        else:
            period = self.inputs.servo_steps * O.dt
            mass, damper = k * (period / (2 * math.pi))**2, k * period / math.pi
            h = self.inputs.control_every * O.dt
            w = (w + h * excess / mass) / (1 + h * damper / mass)
        w = max(-top, min(top, w))
        self.state["w"] = w
        return w

    def _set_speed(self, normal_speed):
        slip = self.inputs.slip_speed if self.state["phase"] == "slip" else 0.0
        self.sc.top.plate_velocity = (slip, 0.0, -normal_speed)

    def _set_friction(self):
        from yade import O
        from yade.wrapper import MatchMaker
        steel, sand = self.sc.steel_material.id, self.sc.grain_material.id
        mu_ss, mu_st = self.inputs.steel_friction, self.inputs.mu_sand_steel
        loop = find_engine("contacts")
        for f in loop.physDispatcher.functors:
            if type(f).__name__ == "Ip2_FrictMat_FrictMat_MindlinPhys":
                f.frictAngle = MatchMaker(matches=((steel, steel, math.atan(mu_ss)), (steel, sand, math.atan(mu_st))),
                                          algo="min")
        steel_ids = set(self.sc.bottom_ids) | set(self.sc.top_ids)
        for i in O.interactions:
            if i.isReal and type(i.phys).__name__ == "MindlinPhys":
                both = i.id1 in steel_ids and i.id2 in steel_ids
                i.phys.tangensOfFrictionAngle = mu_ss if both else mu_st

    def _set_rolling(self):
        """Rolling resistance of the sand-steel contacts (``rolling_resistance`` eta > 0), by YADE's own moment
        law of Hertz-Mindlin (:yref:`Law2_ScGeom_MindlinPhys_Mindlin.includeMoment`); ValueError with no
        sand-steel contact to take k_r from.

        A contact's rolling moment grows by k_r times the relative rolling rotation and is capped at
        eta R_mean F_n (R_mean = (R_1 + R_2) / 2, F_n its normal force). YADE's k_r is one value for all
        contacts [N m/rad]: the mean over the sand-steel contacts at the slip's start of Ai et al.'s
        k_r = 2.25 k_n (eta R_mean)² (their type C, with mu_r R_r = eta R_mean), so that a contact reaches its
        cap after a rotation of about F_n / (2.25 k_n eta R_mean). The steel spheres do not rotate, so
        steel-steel contacts carry none; sand-sand contacts (the plugin's sand law) carry none either. Twisting
        is left free. Kept in the state: ``rolling_stiffness`` [N m/rad] and ``rolling_step_ratio``
        (dt sqrt(k_r / I) of the lightest fragment: the rotational oscillation's phase per step, stable well
        below 2)."""
        eta = self.inputs.rolling_resistance
        if eta == 0:
            return
        from yade import O
        steel_ids = set(self.sc.bottom_ids) | set(self.sc.top_ids)
        pairs = [i for i in O.interactions if i.isReal and type(i.phys).__name__ == "MindlinPhys"
                 and (i.id1 in steel_ids) != (i.id2 in steel_ids)]
        if not pairs:
            raise ValueError("shear: rolling_resistance needs sand-steel contacts, the crushed state has none")
        r_mean = np.array([(i.geom.refR1 + i.geom.refR2) / 2 for i in pairs])
        kn = np.array([i.phys.kn for i in pairs])
        k_r = float(np.mean(ROLLING_STIFFNESS_FACTOR * kn * (eta * r_mean) ** 2))
        loop = find_engine("contacts")
        for f in loop.physDispatcher.functors:
            if type(f).__name__ == "Ip2_FrictMat_FrictMat_MindlinPhys":
                f.eta, f.krot = eta, k_r
        for f in loop.lawDispatcher.functors:
            if type(f).__name__ == "Law2_ScGeom_MindlinPhys_Mindlin":
                f.includeMoment = True
        for i, r in zip(pairs, r_mean):
            i.phys.kr, i.phys.maxBendPl = k_r, eta * r
        inertia = min(O.bodies[g].state.inertia[0] for g in self.grain_ids())
        self.state.update(rolling_stiffness=k_r, rolling_step_ratio=O.dt * math.sqrt(k_r / inertia))

    def _free_rolling(self):
        """Every contact rolls freely from now on (``free_rolling``): eta 0 in the functors that make the sand-sand
        contacts (:yref:`Ip2_SandMat_SandMat_DampedSandPhys`) and that moment the sand-steel ones
        (:yref:`Law2_ScGeom_MindlinPhys_SandSteel`), and the sand-sand contacts' moments and caps set to 0 (a
        sand-steel contact's moment goes to 0 at its next step, at its cap eta R F_n = 0)."""
        from yade import O, Vector3
        loop = find_engine("contacts")
        for f in list(loop.physDispatcher.functors) + list(loop.lawDispatcher.functors):
            if type(f).__name__ in ("Ip2_SandMat_SandMat_DampedSandPhys", "Law2_ScGeom_MindlinPhys_SandSteel"):
                f.rollingResistance = 0.0
        for i in O.interactions:
            if i.isReal and type(i.phys).__name__ == "DampedSandPhys":
                i.phys.rollingLimit, i.phys.momentBend = 0.0, Vector3(0, 0, 0)

    def _control(self):
        from yade import O
        target = self.inputs.crushing.target_force
        excess = target - self.load()
        error = excess / target
        self._set_speed(self._servo(excess))
        phase = self.state["phase"]
        if phase == "load" and abs(error) < HOLD_BAND:
            self.state.update(phase="hold", hold_start=O.iter)
        elif phase == "hold" and O.iter - self.state["hold_start"] >= self.inputs.hold_steps and abs(error) < HOLD_BAND:
            self.state.update(phase="slip", x0=O.bodies[self.sc.top_ids[0]].state.pos[0])
            self._record()
        elif phase == "slip" and self.slip() >= self.inputs.slip_distance:
            self.state.update(phase="done", done=True)
            self.sc.top.plate_velocity = (0.0, 0.0, 0.0)
            self._record()
            hooks.stop_after_this_step()

    # -- records
    def _record(self):
        from yade import O
        if len(self.rec["iteration"]) % BOND_UPDATE_RECORDS == 0:
            self._update_bonds()
        f = plate_forces(self.sc.top_ids, dict(steel=self.sc.bottom_ids, sand=self.grain_ids()))
        normal = {k: float(v[1][2]) for k, v in f.items()}     # the top plate's inward normal is +z
        tangential = {k: -float(v[1][0]) for k, v in f.items()}    # > 0: against the slip along +x
        n_total, t_total = sum(normal.values()), sum(tangential.values())
        values = dict(iteration=O.iter, time=O.time, slip=self.slip(), gap=self.crushing.gap(),
                      normal_load=n_total, tangential_load=t_total,
                      traction=t_total / n_total if n_total > 0 else math.nan,
                      normal_sand_steel=normal["sand"], normal_steel_steel=normal["steel"],
                      tangential_sand_steel=tangential["sand"], tangential_steel_steel=tangential["steel"],
                      steel_contacts=f["steel"][0], sand_contacts=f["sand"][0],
                      iv_bottom=self.sc.bottom.indentation_volume, iv_top=self.sc.top.indentation_volume,
                      depth_bottom=float(self.sc.bottom.plastic_disp.max()),
                      depth_top=float(self.sc.top.plastic_disp.max()), n_fragments=self.n_fragments(),
                      n_breaks=self.n_breaks(), dt=O.dt)
        values.update(self._fragment_motion())
        append_record(self.rec, values)

    def _fragment_motion(self) -> dict:
        """How the fragments move, over the slip speed: ``fragment_drift`` their mass-weighted mean x velocity
        (0: at rest with the bottom plate, 1: carried by the top one, 1/2: rolling between them),
        ``fragment_spin`` their mass-weighted mean |omega| r (1/2 for spheres rolling without sliding between
        the plates); NaN without fragments."""
        from yade import O
        ids = self.grain_ids()
        if not ids:
            return dict(fragment_drift=math.nan, fragment_spin=math.nan)
        m = np.array([O.bodies[i].state.mass for i in ids])
        vx = np.array([O.bodies[i].state.vel[0] for i in ids])
        spin = np.array([O.bodies[i].state.angVel.norm() * O.bodies[i].shape.radius for i in ids])
        v = self.inputs.slip_speed
        return dict(fragment_drift=float(np.dot(m, vx) / m.sum() / v),
                    fragment_spin=float(np.dot(m, spin) / m.sum() / v))

    def measures(self) -> "ShearMeasures":
        """The traction and the load shares over the slip."""
        self._update_bonds()
        r = {k: np.asarray(v, dtype=float) for k, v in self.rec.items()}
        slip = r["slip"]
        sliding = slip > 0
        period = self.inputs.crushing.grid_spec().d
        steady = slip >= steady_start(slip[-1] if len(slip) else 0.0, period)
        target = self.inputs.crushing.target_force

        def mean(x):
            return float(np.mean(x[steady])) if steady.any() else math.nan

        n, t = r["normal_load"], r["tangential_load"]
        drift = traction_drift(slip[steady], r["traction"][steady])

        return ShearMeasures(traction_peak=peak_traction(slip[sliding], r["traction"][sliding], period),
                             traction_steady=mean(r["traction"]),
                             sand_steel_normal_share=load_share(r["normal_sand_steel"], n, steady),
                             sand_steel_tangential_share=load_share(r["tangential_sand_steel"], t, steady),
                             plates_touch=bool(r["steel_contacts"][-1] > 0) if len(slip) else False,
                             slip=float(slip[-1]) if len(slip) else 0.0,
                             normal_load_mean=mean(n),
                             normal_load_error_max=float(np.max(np.abs(n[steady] - target)) / target)
                             if steady.any() else math.nan,
                             breaks_during_shear=self.n_breaks() - self.state["breaks_before"],
                             fragments_off_plates_before=self.state["off_before"],
                             fragments_off_plates_after=self.fragments_off_plates(),
                             max_depth_bottom=float(self.sc.bottom.plastic_disp.max()),
                             max_depth_top=float(self.sc.top.plastic_disp.max()),
                             iv_bottom=self.sc.bottom.indentation_volume, iv_top=self.sc.top.indentation_volume,
                             rolling_stiffness=self.state.get("rolling_stiffness", 0.0),
                             rolling_step_ratio=self.state.get("rolling_step_ratio", 0.0),
                             traction_drift=drift, steady=bool(drift < STEADY_DRIFT))

    def failure(self) -> Optional[str]:
        """How the run failed while it ended normally (:mod:`surfindent.cli.command`), or None: a NaN traction,
        or a mean normal load over the steady part more than :data:`LOAD_TOLERANCE` off its target."""
        m, target = self.measures(), self.inputs.crushing.target_force
        if not (math.isfinite(m.traction_steady) and math.isfinite(m.traction_peak)):
            return "the traction is NaN (the normal load's control failed)"
        if abs(m.normal_load_mean / target - 1) > LOAD_TOLERANCE:
            return (f"the normal load was {m.normal_load_mean:.4g} N over the averaging window, "
                    f"{100 * (m.normal_load_mean / target - 1):+.1f} % off its target {target:.4g} N (at most "
                    f"{100 * LOAD_TOLERANCE:g} %)")
        return None

    def result(self) -> RunResult:
        """What the run's file holds: the inputs; the records (:data:`RECORDED`, units :data:`UNITS`); groups
        ``bottom`` and ``top`` (x, y [m] of every sphere at the start of the slip, depth_before and depth [m])
        and ``fragments`` (position, radius, velocity); the facts and :meth:`measures`."""
        from yade import O
        datasets = {k: np.array(v) for k, v in self.rec.items()}
        groups = {}
        x0 = self.state.get("x0") or 0.0
        shift = {"bottom": 0.0, "top": O.bodies[self.sc.top_ids[0]].state.pos[0] - x0}
        for name, s, ids in (("bottom", self.sc.bottom, self.sc.bottom_ids), ("top", self.sc.top, self.sc.top_ids)):
            xy = np.array([[O.bodies[i].state.pos[0] - shift[name], O.bodies[i].state.pos[1]] for i in ids])
            groups[name] = dict(x=xy[:, 0], y=xy[:, 1], depth=s.plastic_disp,
                                depth_before=np.array(self.state["depth_before"][name]))
        ids = self.grain_ids()
        if ids:
            groups["fragments"] = dict(position=np.array([tuple(O.bodies[i].state.pos) for i in ids]),
                                       radius=np.array([O.bodies[i].shape.radius for i in ids]),
                                       velocity=np.array([tuple(O.bodies[i].state.vel) for i in ids]))
        scalars = dict(asdict(self.measures()), steps=O.iter, simulated_time=O.time, wall_time_s=self.state["wall_s"],
                       source_step=-1 if self.final is None else self.final.iteration,
                       resumed_from_iteration=-1 if self.resumed_from is None else self.resumed_from,
                       checkpoint_reload_steps=self.state.get("reload_steps", []), source=self.source_run)
        return RunResult(dict(inputs_dict(self.inputs), **self.loop_inputs()), units_of(ShearInputs), datasets,
                         groups, scalars, UNITS, self.provenance())


__all__ = ["RECORDED", "UNITS", "ShearInputs", "Shearing", "inputs_dict", "peak_traction", "steady_start", "load_share",
           "MU_STEEL_STEEL",
           "MU_SAND_STEEL"]
