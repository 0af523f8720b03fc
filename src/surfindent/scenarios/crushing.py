"""Crushing of one sand grain between two indentable steel plates up to 900 MPa (docs/model.md §5.5, §8.1).

The scene (:mod:`surfindent.scenarios.crushing_scene`): the grain between a bottom and a top
plate, each the chosen grid with its own flow rule (or rigid). The top plate closes at
``approach_speed`` and is servo-controlled near the target load: its speed is
``approach_speed`` times the relative load error over 5 %, clipped to [-1, 1]; once the
load is within 2 % of the target, the run holds it for ``hold_steps`` and ends at the first
check after that with the load within 2 % again. Every
``check_every`` steps, after integration, every overstressed grain or fragment breaks
(:mod:`surfindent.dem.grain_breaker`).

Sign conventions: gap = height of the top plate's free face above the bottom plate's
original free face [m]; load = inward load summed over a plate's spheres [N] (> 0 when
pressed).

Recorded every ``record_every`` steps: iteration, time, gap, both loads, I_V and largest
plastic depth of both plates, number of fragments, breakage events, dt, plate speed. At the
end: each plate's depth map, the fragments (positions, radii, velocities, cluster labels),
the breakage events, the overlap ratios of all sphere contacts, and the measures of the
paper (:meth:`Crushing.measures`). Checkpoints as the compression's: killed and restarted
with the same inputs, a run resumes from the last one.
"""
from dataclasses import asdict, dataclass

import numpy as np

from ..dem import agglomerate, checkpoint, energy, hooks, vtk_output
from ..dem.grain_breaker import GrainBreaker
from ..dem.contacts import load_between, sphere_overlap_ratios, touching_pairs
from ..dem.run_loop import CheckpointedRun, Hook, append_record
from ..io.hdf5 import RunResult
from ..models import clusters, fragment_sizes, granular
from ..models.inputs import key_of, units_of
from .crushing_scene import CrushingInputs, build, inputs_dict

ENERGY = tuple(f"energy_{t}" for t in energy.TERMS)        # the books along the run (surfindent.dem.energy)
RECORDED = ("iteration", "time", "gap", "load_top", "load_bottom", "iv_bottom", "iv_top", "depth_bottom",
            "depth_top", "n_fragments", "n_breaks", "dt", "speed", "wall_time") + ENERGY
UNITS = dict(iteration="-", time="s", gap="m", load_top="N", load_bottom="N", iv_bottom="m^3", iv_top="m^3",
             depth_bottom="m", depth_top="m", n_fragments="-", n_breaks="-", dt="s", speed="m/s", wall_time="s",
             **dict.fromkeys(ENERGY, "J"))
ONSET_DEPTH = 1e-6      # a plate starts to indent when a grid sphere reaches this plastic depth [m]
EVENT_FIELDS = ("iteration", "time", "radius", "force", "stress", "strength", "volume_before", "volume_after",
                "mass_before", "mass_after", "kinetic_before", "kinetic_after", "elastic_before", "elastic_after",
                "fraction")
REGION_MARGIN = 1e-3    # the cluster region of a plate: within 1 mm of the largest cluster's footprint [m]
HOLD_BAND = 0.02        # the hold starts once the load is within 2 % of the target
SERVO_BAND = 0.05       # full approach speed beyond 5 % load error
INERTIAL_FROM_LOAD = 0.01   # the inertial number is reported from 1 % of the target load on
# an agglomerate's broken bonds are marked every 10 records (a pass over all contacts: 47 ms at 22,652 contacts, 7 % of
# a full run's step at every record); a bond broken since shows in the records and the fragments up to 10 records late
BOND_UPDATE_RECORDS = 10
UNLOAD_SNAPSHOT = "crushing_loaded"     # O.saveTmp's name for the loaded scene while the unloading test runs
LARGE_CLUSTER_SHARE = 0.05      # unloaded, a bonded cluster of at least this share of the grain's mass counts as large


def outside_plates(positions: "np.typing.ArrayLike", inputs: CrushingInputs) -> np.ndarray:
    """Which fragment centres (N, 2 or 3) [m] lie farther out than the plates' edges less one grid sphere (N,)."""
    xy = np.asarray(positions, dtype=float).reshape(len(positions), -1)[:, :2]
    return np.max(np.abs(xy), axis=1) > inputs.plate_side / 2 - inputs.rs


def off_plates(positions, inputs: CrushingInputs) -> int:
    """Fragments whose centres lie farther out than the plates' edges less one grid sphere
    (squeezed out of the gap, or the plates too small).

    Parameters
    ----------
    positions : array of shape (N, 2 or 3)
        Fragment centres [m] (x, y first).
    inputs : CrushingInputs

    Returns
    -------
    int
    """
    return int(np.sum(outside_plates(positions, inputs))) if len(positions) else 0


@dataclass(frozen=True)
class CrushingMeasures:
    """The paper's measures at the end of a crushing, and the model's own checks (file attributes).

    Attributes
    ----------
    max_depth_bottom, max_depth_top : float
        Largest plastic depth of each plate [m].
    iv_bottom, iv_top : float
        Indentation volume of each plate [m³].
    iv_bottom_region, iv_top_region : float
        Of the grid spheres within :data:`REGION_MARGIN` of the largest cluster's footprint [m³].
    plates_touch : bool
        Plate-plate contacts at the end.
    plate_contacts : int
        Their number.
    plate_load : float
        The load they carry [N] (> 0: pushes the top plate up).
    plate_contact_load_share : float
        Of the top plate's load [-].
    fragments, cluster_fragments : int
        All fragments; those of the largest cluster.
    cluster_length, cluster_height : float
        Of the largest cluster, in the plate plane and across it [m].
    overlap_ratio_p80, overlap_ratio_max : float
        Elastic overlap / smaller radius of the fragments' contacts [-].
    solid_volume_ratio : float
        Summed fragment volumes / the grain's [-].
    d10, d50, d90 : float
        Fragment diameters by mass [m].
    onset_share_below_limit : float
        Share of the fragments, by number, below the breakage limit when a plate first indents
        (a grid sphere at :data:`ONSET_DEPTH`) [-]; NaN if none did.
    onset_load : float
        The top plate's load then [N] (NaN if none did).
    energy_residual_share : float
        The books' residual over the work in at the end (:mod:`surfindent.dem.energy`; < 0:
        energy created) [-].
    energy_release_share : float
        The energy the rest overlaps' release put in, over the work in [-].
    events : int
        Breaks.
    fragments_off_plates : int
        Centres farther out than the plates' edges less one grid sphere (squeezed out of the
        gap, or the plates too small).
    off_plates_mass_share : float
        Their share of the fragments' mass [-].
    spread_r90 : float
        Radius about the grain's axis that holds 90 % of the fragments' mass [m]
        (:func:`~surfindent.models.clusters.mass_radius`).
    cluster_solid_fraction : float
        The largest cluster's fragment volume over the volume it occupies [-]
        (:func:`~surfindent.models.clusters.solid_fraction`, voxels of a quarter of the smallest
        fragment's radius): above 1 where fragments interpenetrate.
    inertial_number_max : float
        The largest inertial number of the closing over the records at 1 % of the target load or more
        (:func:`~surfindent.models.granular.inertial_number`: the plate's speed over the layer's height,
        the gap plus both plates' largest depths, the
        fragments' volume-mean diameter d0 n^(-1/3), the density the run used, the load over
        the loaded area as the pressure: an upper bound, the cluster carries it on less) [-].
    grain_bonds_intact_share : float
        An agglomerate's grain bonds that still hold, over all it had [-]; NaN for a sphere grain.

    A sphere grain's fragments are its spheres; an agglomerate's are the clusters of its spheres joined by intact grain
    bonds (:meth:`Crushing.fragment_diameters`): ``fragments``, ``cluster_fragments``, ``d10``-``d90`` and the onset's
    share count those, ``events`` the broken grain bonds; the other measures are of the spheres.
    """
    max_depth_bottom: float
    max_depth_top: float
    iv_bottom: float
    iv_top: float
    iv_bottom_region: float
    iv_top_region: float
    plates_touch: bool
    plate_contacts: int
    plate_load: float
    plate_contact_load_share: float
    fragments: int
    cluster_fragments: int
    cluster_length: float
    cluster_height: float
    overlap_ratio_p80: float
    overlap_ratio_max: float
    solid_volume_ratio: float
    d10: float
    d50: float
    d90: float
    onset_share_below_limit: float
    onset_load: float
    energy_residual_share: float
    energy_release_share: float
    events: int
    fragments_off_plates: int
    off_plates_mass_share: float
    spread_r90: float
    cluster_solid_fraction: float
    inertial_number_max: float
    grain_bonds_intact_share: float


class Crushing(CheckpointedRun):
    """One crushing run: scene, plate control, breakage, records, checkpoints.

    :meth:`run` (:class:`~surfindent.dem.run_loop.CheckpointedRun`) builds the scene (or
    resumes from ``checkpoint_dir``), closes the plates to the target load and holds it.

    Parameters
    ----------
    inputs : CrushingInputs
    checkpoint_dir : str, optional
    checkpoint_every : int, optional
        [steps], >= 1; the run also advances in chunks of at most this many steps.
    progress : callable, optional
        Called with a dict (iteration, gap [m], load [N], fragments, events, steps_per_s,
        elapsed_s, fraction: load / target) every ``progress_every_s`` seconds.
    progress_every_s : float, optional
        [s].
    vtk : VtkRequest, optional
        VTK files for ParaView (:mod:`surfindent.dem.vtk_output`): every ``vtk.every`` steps
        and at the end; the plates are ``bottom`` and ``top``, the grains the grain or its
        fragments. Not part of the checkpoint key: a run resumes with or without it.

    Raises
    ------
    ValueError
        If ``checkpoint_every`` is not a whole number >= 1 (:func:`~surfindent.dem.checkpoint.check_interval`).

    Attributes
    ----------
    vtk_output : VtkOutput or None
        The VTK writer (after :meth:`run` starts, with ``vtk``).
    """

    def __init__(self, inputs: CrushingInputs, checkpoint_dir: str = None, checkpoint_every: int = 50_000,
                 progress=None, progress_every_s: float = 30.0, vtk: vtk_output.VtkRequest = None):
        super().__init__("crushing", checkpoint_dir, checkpoint_every, progress, progress_every_s,
                         max_steps=inputs.max_steps)
        self.inputs = inputs
        self.vtk = vtk
        self.rec = {k: [] for k in RECORDED}
        self._loaded = None          # the loaded scene's result, kept while the unloading test runs
        self._fragment_count = None  # an agglomerate's (intact bonds, fragments) when last counted
        self._unloaded = {}

    def run(self) -> "Crushing":
        """:meth:`~surfindent.dem.run_loop.CheckpointedRun.run`, then (``unload``) the unloading test
        (:meth:`unload`) on the loaded scene, which is then put back: :meth:`result` and the final state are the
        loaded scene's, with the test's measures added.

        Returns
        -------
        Crushing
        """
        super().run()
        if self.inputs.unload and self._loaded is None:
            self._loaded = self._result_now()
            self._unloaded = self.unload()
        return self

    def unload(self) -> dict:
        """The unloading test: the top plate lifted by its ``lift`` at the approach speed, the scene left to rest
        ``hold_steps`` steps (no breakage, no records), the clusters of fragments joined by intact wet bonds measured;
        then the loaded scene is read back (``O.saveTmp``/``O.loadTmp``).

        Returns
        -------
        dict
            ``cluster_after_unload_share``: the mass share of the heaviest bonded cluster [-] (dry: the heaviest
            fragment's); ``second_cluster_after_unload_share``: the next one's [-]; ``large_clusters_after_unload``:
            how many hold at least :data:`LARGE_CLUSTER_SHARE` of the mass [-] (one large cluster, or several
            smaller ones, as the crushing tests found: docs/validation.md); ``unload_rest_speed``: the fastest
            fragment's speed at the end of the rest [m/s].
        """
        from yade import O
        self.ledger.fold()
        kept = {s.label: s.checkpoint_state() for s in self.surfaces()}
        with checkpoint.ctrl_c_deferred():
            O.saveTmp(UNLOAD_SNAPSHOT)
        vtk_output.attach(f"{self.name}_vtk")        # no VTK files of the unloading: the last ones are the loaded scene
        phase, target = self.state["phase"], self.gap() + self.inputs.lift
        self.state["phase"] = "unload"
        self._set_speed(-self.inputs.approach_speed)
        chunk = self.inputs.steps(self.inputs.check_every)
        for _ in range(int(2 * self.inputs.lift / (self.inputs.approach_speed * O.dt) / chunk) + 10):
            if self.gap() >= target:
                break
            O.run(chunk, True)
        self._set_speed(0.0)
        O.run(self.inputs.steps(self.inputs.hold_steps), True)
        ids = self.grain_ids()
        labels = clusters.cluster_labels(len(ids), touching_pairs(ids, bonded=True))
        masses = [O.bodies[i].state.mass for i in ids]
        shares = clusters.mass_shares(labels, masses)
        out = dict(cluster_after_unload_share=float(shares[0]),
                   second_cluster_after_unload_share=float(shares[1]) if len(shares) > 1 else 0.0,
                   large_clusters_after_unload=int(np.sum(shares >= LARGE_CLUSTER_SHARE)),
                   unload_rest_speed=max(O.bodies[i].state.vel.norm() for i in ids))
        with checkpoint.ctrl_c_deferred():
            O.loadTmp(UNLOAD_SNAPSHOT)
        self.state["phase"] = phase
        self.attach()
        for s in self.surfaces():
            s.restore(kept[s.label])
        return out

    # -- the run's parts (surfindent.dem.run_loop)
    def key(self) -> dict:
        """Identity of the run for checkpoints: the inputs and the scene layout.

        Returns
        -------
        dict
        """
        return dict(key_of(self.inputs), scene_layout=checkpoint.scene_layout(), what="crushing")

    def setup(self, resuming: bool) -> None:
        """Build the scene and the breakage (also when resuming: the ids are deterministic).

        Parameters
        ----------
        resuming : bool
        """
        self.sc = build(self.inputs)
        self.breaker = GrainBreaker(self.inputs.breakage_law(), self.sc.grain_material, self.sc.steel_material,
                                    np.random.default_rng(self.inputs.seed))
        if self.vtk is not None:
            plates = [vtk_output.Plate("bottom", self.sc.bottom_ids, self.sc.bottom),
                      vtk_output.Plate("top", self.sc.top_ids, self.sc.top)]
            self.vtk_output = vtk_output.VtkOutput(self.vtk, plates, self.grain_ids)

    def start(self) -> None:
        """The grain's strength (an agglomerate's spheres never split: its bonds break); the top plate closes at the
        approach speed."""
        self.breaker.register(self.sc.grain_ids, breakable=self.sc.grain_bonds is None)
        self.state = dict(phase="approach", speed=self.inputs.approach_speed, hold_start=None, done=False,
                          wall_s=0.0, indent_onset=None)
        self._set_speed(self.inputs.approach_speed)

    def resume(self, saved) -> None:
        """Records, state and the breakage's strengths, events and random state.

        Parameters
        ----------
        saved : Checkpoint
        """
        self.rec, self.state = saved.records, saved.state
        for k in RECORDED:      # a series recorded since the checkpoint was made: unknown before
            self.rec.setdefault(k, [float("nan")] * len(self.rec["iteration"]))
        self.breaker.load_state_dict(saved.snapshots["breakage"])
        if self.sc.grain_bonds is not None:
            self.sc.grain_bonds = agglomerate.GrainBonds.from_state_dict(saved.snapshots["grain_bonds"])

    def hooks(self) -> list:
        """Plate control, breakage check, records.

        Returns
        -------
        list of Hook
        """
        steps = self.inputs.steps
        return [Hook("crushing_control", self._control, steps(self.inputs.control_every)),
                Hook("crushing_breakage", self.break_overstressed, steps(self.inputs.check_every)),
                Hook("crushing_record", self._record, steps(self.inputs.record_every))]

    def surfaces(self) -> list:
        """Both plates' surfaces.

        Returns
        -------
        list
        """
        return [self.sc.bottom, self.sc.top]

    def after_load(self) -> None:
        """The fragments' and the steel's materials, from the scene; the energy books count YADE's sums
        from their values now."""
        from yade import O
        self.ledger = energy.EnergyLedger(self.state)
        self.ledger.rebase()
        self.sc.grain_material = next(m for m in O.materials if m.label == self.sc.grain_material.label)
        self.sc.steel_material = next(m for m in O.materials if m.label == self.sc.steel_material.label)
        self.breaker.material, self.breaker.steel = self.sc.grain_material, self.sc.steel_material

    def checkpoint_records(self) -> tuple:
        """The records, and the breakage's state as the snapshots.

        Returns
        -------
        tuple
        """
        self.ledger.fold()
        return self.rec, self.snapshots()

    def snapshots(self) -> dict:
        """The breakage's state and an agglomerate's bonds, as a checkpoint keeps them (JSON-able).

        Returns
        -------
        dict
        """
        out = {"breakage": self.breaker.state_dict()}
        if self.sc.grain_bonds is not None:
            out["grain_bonds"] = self.sc.grain_bonds.state_dict()
        return out

    def stuck(self) -> str:
        """The message past max_steps.

        Returns
        -------
        str
        """
        return f"crushing did not end within {self.inputs.max_steps} steps"

    def report(self, timing: dict) -> None:
        """Progress: gap, load and its fraction of the target, fragments, breakage events, phase.

        Parameters
        ----------
        timing : dict
            As :meth:`~surfindent.dem.run_loop.CheckpointedRun.report`.
        """
        self.progress(dict(iteration=timing["iteration"], gap=self.gap(), load=self.load(),
                           fraction=self.load() / self.inputs.target_force, fragments=self.fragment_count(),
                           events=self.breaks(), steps_per_s=timing["steps_per_s"],
                           elapsed_s=timing["elapsed_s"], phase=self.state["phase"]))

    def grain_ids(self) -> list:
        """Ids of the grain's spheres now: the grain or its fragments (breakable or below the limit), or the
        agglomerate's spheres."""
        return self.breaker.grain_ids

    def fragment_diameters(self, ids: list = None) -> tuple:
        """The fragments now: spheres, or (agglomerate) clusters of spheres joined by intact grain bonds
        (:class:`~surfindent.dem.agglomerate.GrainBonds`, as of its last update).

        Parameters
        ----------
        ids : list, optional
            :meth:`grain_ids` (given: the caller's).

        Returns
        -------
        diameters : ndarray
            Volume-equivalent diameter of each fragment [m].
        labels : ndarray
            Each of ``ids``' fragment (index into ``diameters``).
        """
        from yade import O
        ids = self.grain_ids() if ids is None else ids
        radii = [O.bodies[i].shape.radius for i in ids]
        labels = np.arange(len(ids)) if self.sc.grain_bonds is None else self.sc.grain_bonds.fragment_labels(ids)
        return fragment_sizes.fragment_diameters(radii, labels), labels

    def fragment_count(self) -> int:
        """The number of fragments now (:meth:`fragment_diameters`; an agglomerate's counted again only when a bond
        broke since)."""
        bonds = self.sc.grain_bonds
        if bonds is None:
            return len(self.grain_ids())
        intact = int(bonds.intact.sum())
        if self._fragment_count is None or self._fragment_count[0] != intact:
            self._fragment_count = (intact, len(self.fragment_diameters()[0]))
        return self._fragment_count[1]

    def breaks(self) -> int:
        """Breaks so far: breakage events, or (agglomerate) grain bonds broken as of their last update."""
        if self.sc.grain_bonds is None:
            return len(self.breaker.events)
        return int(np.sum(~self.sc.grain_bonds.intact))

    # -- control
    def load(self) -> float:
        """Load on the top plate now [N]."""
        return float(np.sum(self.sc.top.load))

    def gap(self) -> float:
        """Distance between the plates' free faces [m] (their rigid positions: a sphere's
        height less its own plastic displacement)."""
        from yade import O
        top = O.bodies[self.sc.top_ids[0]].state.pos[2] - float(self.sc.top.plastic_disp[0]) - self.inputs.rs
        bottom = O.bodies[self.sc.bottom_ids[0]].state.pos[2] + float(self.sc.bottom.plastic_disp[0]) + self.inputs.rs
        return top - bottom

    def _set_speed(self, speed):
        self.state["speed"] = speed
        if self.inputs.symmetric:
            self.sc.top.plate_velocity = (0.0, 0.0, -speed / 2)
            self.sc.bottom.plate_velocity = (0.0, 0.0, speed / 2)
        else:
            self.sc.top.plate_velocity = (0.0, 0.0, -speed)

    def _control(self):
        from yade import O
        if self.state["phase"] == "unload":
            return
        target = self.inputs.target_force
        error = (target - self.load()) / target
        self._set_speed(self.inputs.approach_speed * max(-1.0, min(1.0, error / SERVO_BAND)))
        if self.state["phase"] == "approach" and abs(error) < HOLD_BAND:
            self.state.update(phase="hold", hold_start=O.iter)
        held = O.iter - self.state["hold_start"] if self.state["phase"] == "hold" else -1
        if held >= self.inputs.steps(self.inputs.hold_steps) and abs(error) < HOLD_BAND:
            self._set_speed(0.0)
            self.state["done"] = True
            if self.sc.grain_bonds is not None:
                self.sc.grain_bonds.update()        # the last record's fragments are the run's
            self._record()
            hooks.stop_after_this_step()
        if self.state["indent_onset"] is None and \
                max(self.sc.bottom.plastic_disp.max(), self.sc.top.plastic_disp.max()) >= ONSET_DEPTH:
            if self.sc.grain_bonds is not None:
                self.sc.grain_bonds.update()
            sizes, _ = self.fragment_diameters()
            self.state["indent_onset"] = dict(iteration=O.iter, fragments=int(len(sizes)), load=self.load(),
                                              below_limit=float(np.mean(sizes < self.inputs.d_limit)))

    def break_overstressed(self) -> None:
        """Break every overstressed grain (the breakage hook); the time step follows the fragments. A release paid by
        the breaks (``release_budget``) runs, until the next check, only while it has put back less energy than the
        breaks removed."""
        from yade import O
        if self.state["phase"] == "unload":
            return
        if self.breaker.check():
            # the time stepper updates every 10 steps; until then, the step the fragments need
            O.dt *= self.breaker.params.dt_ratio
        if self.inputs.release_budget == "breaks":
            sand, _ = energy.laws()
            paid = self.ledger.totals()["sand_release"] < self.breaker.removed_energy()
            sand.releaseSpeed = self.inputs.grain_release_speed if paid else 0.0

    # -- records
    def _books(self) -> dict:
        """The energy books now (:meth:`surfindent.dem.energy.EnergyLedger.balance`) [J]."""
        return self.ledger.balance(self.sc.bottom.plastic_work + self.sc.top.plastic_work,
                                   self.breaker.removed_energy(), release_paid=self.inputs.release_budget == "breaks")

    def _record(self):
        from yade import O
        if self.state["phase"] == "unload":
            return
        if self.sc.grain_bonds is not None and len(self.rec["iteration"]) % BOND_UPDATE_RECORDS == 0:
            self.sc.grain_bonds.update()
        values = dict(iteration=O.iter, time=O.time, gap=self.gap(), load_top=self.load(),
                      load_bottom=float(np.sum(self.sc.bottom.load)), iv_bottom=self.sc.bottom.indentation_volume,
                      iv_top=self.sc.top.indentation_volume, depth_bottom=float(self.sc.bottom.plastic_disp.max()),
                      depth_top=float(self.sc.top.plastic_disp.max()), n_fragments=self.fragment_count(),
                      n_breaks=self.breaks(), dt=O.dt, speed=self.state["speed"], wall_time=self.wall_s(),
                      **{f"energy_{k}": v for k, v in self._books().items()})
        append_record(self.rec, values)

    def measures(self) -> CrushingMeasures:
        """The paper's measures at the end of the run, and the model's own checks.

        Returns
        -------
        CrushingMeasures
        """
        from yade import O
        ids = self.grain_ids()
        pos = np.array([tuple(O.bodies[i].state.pos) for i in ids])
        rad = np.array([O.bodies[i].shape.radius for i in ids])
        labels = clusters.cluster_labels(len(ids), touching_pairs(ids))
        biggest = labels == 0
        bonds = self.sc.grain_bonds
        if bonds is not None:
            bonds.update()
        sizes, fragment_of = self.fragment_diameters(ids)
        n_touch, plate_load = load_between(self.sc.top_ids, self.sc.bottom_ids)    # > 0: pushes the top plate up
        ratios = sphere_overlap_ratios(ids)
        onset = self.state.get("indent_onset")
        books = self._books()
        outside = outside_plates(pos, self.inputs)
        off = int(np.sum(outside))
        d10, d50, d90 = fragment_sizes.mass_percentiles(sizes)
        region = {}
        for name, s, plate in (("bottom", self.sc.bottom, self.sc.bottom_ids), ("top", self.sc.top, self.sc.top_ids)):
            xy = np.array([tuple(O.bodies[i].state.pos)[:2] for i in plate])
            near = clusters.near_footprint(xy, pos[biggest, :2], rad[biggest], REGION_MARGIN)
            region[name] = float(self.sc.area_per_sphere * np.sum(s.plastic_disp[near]))
        load = self.load()
        return CrushingMeasures(max_depth_bottom=float(self.sc.bottom.plastic_disp.max()),
                                max_depth_top=float(self.sc.top.plastic_disp.max()),
                                iv_bottom=self.sc.bottom.indentation_volume, iv_top=self.sc.top.indentation_volume,
                                iv_bottom_region=region["bottom"], iv_top_region=region["top"],
                                plates_touch=bool(n_touch > 0), plate_contacts=n_touch, plate_load=plate_load,
                                plate_contact_load_share=float(plate_load / load) if load > 0 else 0.0,
                                fragments=len(sizes), cluster_fragments=len(np.unique(fragment_of[biggest])),
                                cluster_length=clusters.in_plane_length(pos[biggest], rad[biggest]),
                                cluster_height=clusters.height(pos[biggest], rad[biggest]),
                                overlap_ratio_p80=float(np.percentile(ratios, 80)) if len(ratios) else 0.0,
                                overlap_ratio_max=float(ratios.max()) if len(ratios) else 0.0,
                                solid_volume_ratio=float(np.sum(rad**3) / (self.inputs.diameter / 2)**3),
                                d10=float(d10), d50=float(d50), d90=float(d90),
                                onset_share_below_limit=onset["below_limit"] if onset else float("nan"),
                                onset_load=onset["load"] if onset else float("nan"),
                                energy_residual_share=books["residual"] / books["work_in"] if books["work_in"] > 0
                                else float("nan"),
                                energy_release_share=books["release"] / books["work_in"] if books["work_in"] > 0
                                else float("nan"),
                                events=self.breaks(), fragments_off_plates=off,
                                off_plates_mass_share=float(np.sum(rad[outside] ** 3) / np.sum(rad ** 3)),
                                spread_r90=clusters.mass_radius(pos, rad, 0.9),
                                cluster_solid_fraction=clusters.solid_fraction(pos[biggest], rad[biggest],
                                                                               float(rad.min()) / 4),
                                inertial_number_max=self._inertial_number_max(),
                                grain_bonds_intact_share=float(np.mean(bonds.intact)) if bonds is not None and
                                len(bonds.intact) else float("nan"))

    def _inertial_number_max(self) -> float:
        rec = {k: np.asarray(self.rec[k], dtype=float)
               for k in ("speed", "gap", "depth_bottom", "depth_top", "load_top", "n_fragments")}
        loaded = rec["load_top"] >= INERTIAL_FROM_LOAD * self.inputs.target_force
        if not loaded.any():
            return float("nan")
        density = self.sc.grain_material.density          # the sand's, times the run's density scaling
        height = rec["gap"] + rec["depth_bottom"] + rec["depth_top"]     # the layer, with what sank into the plates
        i = granular.inertial_number(rec["speed"][loaded], height[loaded],
                                     rec["load_top"][loaded] / self.inputs.loaded_area, density,
                                     self.inputs.diameter * rec["n_fragments"][loaded] ** (-1.0 / 3.0))
        return float(np.nanmax(i))

    def result(self) -> RunResult:
        """What the run's file holds.

        Returns
        -------
        RunResult
            The inputs; the records (:data:`RECORDED`, units :data:`UNITS`); groups ``bottom`` and ``top``
            (x, y [m], depth [m] of every sphere), ``fragments`` (each sphere's position, radius, velocity,
            cluster, and fragment: :meth:`fragment_diameters`' labels), ``events`` (one row per breakage),
            ``overlap`` (ratios of all sphere contacts); the facts and :meth:`measures` of the loaded scene, and
            the unloading test's (:meth:`unload`; NaN without it).
        """
        out = self._loaded if self._loaded is not None else self._result_now()
        out.scalars.update(dict(dict(cluster_after_unload_share=float("nan"), unload_rest_speed=float("nan"),
                                     second_cluster_after_unload_share=float("nan"),
                                     large_clusters_after_unload=float("nan")), **self._unloaded))
        return out

    def _result_now(self) -> RunResult:
        from yade import O
        datasets = {k: np.array(v) for k, v in self.rec.items()}
        groups = {}
        for name, s, ids in (("bottom", self.sc.bottom, self.sc.bottom_ids), ("top", self.sc.top, self.sc.top_ids)):
            xy = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in ids])
            groups[name] = dict(x=xy[:, 0], y=xy[:, 1], depth=s.plastic_disp)
        ids = self.grain_ids()
        pos = np.array([tuple(O.bodies[i].state.pos) for i in ids])
        groups["fragments"] = dict(position=pos, radius=np.array([O.bodies[i].shape.radius for i in ids]),
                                   velocity=np.array([tuple(O.bodies[i].state.vel) for i in ids]),
                                   cluster=clusters.cluster_labels(len(ids), touching_pairs(ids)),
                                   fragment=self.fragment_diameters(ids)[1])
        ev = self.breaker.events
        groups["events"] = {k: np.array([e[k] for e in ev], dtype=float) for k in EVENT_FIELDS} \
            if ev else {"iteration": np.zeros(0)}
        groups["overlap"] = dict(ratio=sphere_overlap_ratios(ids))
        scalars = dict(asdict(self.measures()), steps=O.iter, simulated_time=O.time,
                       wall_time_s=self.state["wall_s"],
                       area_per_sphere=self.sc.area_per_sphere, n_bottom=len(self.sc.bottom_ids),
                       n_top=len(self.sc.top_ids),
                       resumed_from_iteration=-1 if self.resumed_from is None else self.resumed_from,
                       checkpoint_reload_steps=self.state.get("reload_steps", []))
        return RunResult(dict(inputs_dict(self.inputs), **self.loop_inputs()), units_of(CrushingInputs), datasets,
                         groups, scalars, UNITS, self.provenance())


__all__ = ["RECORDED", "UNITS", "CrushingInputs", "Crushing", "build", "inputs_dict", "off_plates"]
