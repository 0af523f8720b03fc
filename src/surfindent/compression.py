"""Granular compression of a sand sample on the indentable surface (spec section 6).

The prepared sample (:mod:`surfindent.sample`) is placed on a surface in its box: the grid
(free face at z = 0, trimmed to the box footprint plus a margin; a_s of the full
``grid_size`` x ``grid_size`` plate), or a smooth plane at z = 0. The plane that compacted
the sample starts where it stopped and moves down by the loading path.

Modes: ``plastic`` (flow rule, hardness H), ``elastic`` (rigid grid), ``plane`` (smooth floor).
Real friction (sand mu, steel 0.4: sand-steel contacts get 0.4, the smaller), real gravity,
no numerical damping (Hertz-Mindlin viscous damping with the sand's e_n only).

Loading speed (quasi-static criterion): the plane moves at the speed that keeps the
inertial number I = gamma_dot d sqrt(rho/P) at ``inertial`` (default 2e-3: halving it to
1e-3 changes the final force and I_V by < 0.5 %, measured on the small and on the full
sample; see the README), with gamma_dot = v/h (h: plane height above the floor),
d the mass-weighted mean diameter d[4,3] and P = max(plane force, preload)/box area; it is
updated every ``control_every`` steps and may grow by at most 10 % per update.
Time step: GlobalStiffnessTimeStepper (stiffness of the actual contacts, safety
``dt_safety``), capped by YADE's PWaveTimeStep.

Sign conventions: path = downward plane displacement from its start [m] (>= 0); force =
upward force of the grains on the plane [N] (>= 0 in compression); floor force = downward
force of the grains on the surface [N].

Long runs write checkpoints (:mod:`surfindent.checkpoint`); restarted with the same
inputs, a run resumes from the last one.
"""
import math
import os
import time
from dataclasses import asdict, dataclass

import numpy as np

from . import checkpoint, granular_stats, masks, pyhooks, scene
from . import engine as rule
from .grid import GridSpec, add_grid
from .materials import SANDS, STEEL
from .sample import add_box, load as load_sample, plane_speed, time_stepper, volume_mean_diameter

MODES = ("plastic", "elastic", "plane")
RECORDED = ("iteration", "time", "path", "force", "floor_force", "indentation_volume", "yield_area",
            "speed", "dt", "inertial_number")
UNITS = dict(iteration="-", time="s", path="m", force="N", floor_force="N", indentation_volume="m^3",
             yield_area="m^2", speed="m/s", dt="s", inertial_number="-")


@dataclass(frozen=True)
class CompressionInputs:
    """sample: path of a sample file; rs [m], ov [-]: grid; mode: plastic|elastic|plane;
    hardness H [Pa] (plastic); loading_path [m]; inertial: target inertial number;
    dt_safety: of the time stepper; grid_size [m]: side of the full plate (for a_s and for
    ``full_grid``); full_grid: build the whole plate instead of trimming it;
    record_every, control_every [steps]; snapshots: fractions of the path at which the
    histograms and the depth map are stored."""
    sample: str
    rs: float = 0.15e-3
    ov: float = 2.0
    mode: str = "plastic"
    hardness: float = 5e9
    loading_path: float = 0.22e-3
    inertial: float = 2e-3
    dt_safety: float = 0.5
    grid_size: float = 1e-2
    full_grid: bool = False
    record_every: int = 50
    control_every: int = 10
    snapshots: tuple = (0.25, 0.5, 0.75, 1.0)
    max_steps: int = 50_000_000

    def __post_init__(self):
        if self.mode not in MODES:
            raise ValueError(f"compression: mode must be one of {MODES}, got {self.mode!r}")
        numbers = (self.rs, self.ov, self.hardness, self.loading_path, self.inertial, self.dt_safety, self.grid_size)
        checks = [(all(math.isfinite(v) for v in numbers), "inputs must be finite"),
                  (self.rs > 0, "rs must be > 0"), (self.ov >= 1, "ov must be >= 1"),
                  (self.hardness > 0, "hardness must be > 0"),
                  (self.loading_path > 0, "loading path must be > 0"),
                  (0 < self.inertial <= 0.1, "inertial number must be in (0, 0.1]"),
                  (0 < self.dt_safety <= 1, "dt_safety must be in (0, 1]"),
                  (self.record_every >= 1 and self.control_every >= 1, "record/control periods must be >= 1"),
                  (all(0 < s <= 1 for s in self.snapshots), "snapshots must be fractions in (0, 1]")]
        for ok, msg in checks:
            if not ok:
                raise ValueError(f"compression: {msg}")

    @property
    def plastic(self):
        return self.mode == "plastic"


@dataclass
class Scene:
    """Body ids and handles of a built compression scene."""
    grain_ids: list
    grid_ids: list
    floor_id: object
    plane_id: int
    side_ids: list
    area_per_sphere: float
    inside: np.ndarray               # grid spheres whose centre lies under the sample (box footprint)
    grid_xy: np.ndarray
    surface: object = None


def build(inputs, smp):
    """Reset YADE's scene and build surface, grains, box and engines from sample ``smp``."""
    from yade import O, utils
    O.resetThisScene()
    sand = SANDS[smp.sand]
    grain_mat, steel_mat = sand.yade(), STEEL.yade()
    O.materials.append([grain_mat, steel_mat])
    grid_ids, a_s = [], float("nan")
    if inputs.mode != "plane":
        half = inputs.grid_size / 2.0
        centre = smp.box / 2.0
        spec = GridSpec(rs=inputs.rs, ov=inputs.ov, L=inputs.grid_size, W=inputs.grid_size,
                        x0=centre - half, y0=centre - half, top_z=0.0)
        margin = inputs.rs + spec.d
        trim = None if inputs.full_grid else (0.0, smp.box, 0.0, smp.box, margin)
        grid_ids, props = add_grid(spec, material=steel_mat, trim=trim)
        a_s = props.a_s
    grain_ids = list(O.bodies.append([utils.sphere(tuple(map(float, c)), float(r), material=grain_mat,
                                                   mask=masks.GRAIN)
                                      for c, r in zip(smp.positions, smp.radii)]))
    box = add_box(smp.box, smp.plane_z, steel_mat, floor=inputs.mode == "plane")
    xy = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in grid_ids]).reshape(-1, 2)
    inside = (xy[:, 0] >= 0) & (xy[:, 0] <= smp.box) & (xy[:, 1] >= 0) & (xy[:, 1] <= smp.box)
    surface = rule.surface_engine(grid_ids, inputs.hardness, a_s, rule.BOTTOM, label="surface") \
        if inputs.plastic else None
    dt_max = utils.PWaveTimeStep()
    O.engines = scene.engines([surface] if surface is not None else [], gravity=(0, 0, -9.81),
                              restitution=sand.restitution, damping=0.0,
                              time_stepper=time_stepper(inputs.dt_safety, dt_max))
    O.dt = inputs.dt_safety * dt_max
    return Scene(grain_ids, grid_ids, box.floor, box.plane, box.sides, a_s, inside, xy, surface)


def find_engine(label):
    """The engine of O.engines with this label, or None."""
    from yade import O
    for e in O.engines:
        if getattr(e, "label", "") == label:
            return e
    return None


class Compression:
    """One compression run: scene, plane control, records, snapshots, checkpoints.

    ``run()`` builds the scene (or resumes from ``checkpoint_dir``) and advances until the
    loading path is reached; ``results()`` returns the arrays to store.
    """

    def __init__(self, inputs, checkpoint_dir=None, checkpoint_every=20_000, progress=None,
                 progress_every_s=30.0):
        self.inputs = inputs
        self.smp = load_sample(inputs.sample)
        self.sand = SANDS[self.smp.sand]
        self.d43 = volume_mean_diameter(self.smp.radii)
        self.area = self.smp.box**2
        self.checkpoint_dir = checkpoint_dir
        self.checkpoint_every = checkpoint_every
        self.progress = progress
        self.progress_every_s = progress_every_s
        self.rec = {k: [] for k in RECORDED}
        self.snaps = {"path": [], "contacts_hist": [], "angle_hist": [], "n_contacts": [], "depth": []}
        self.state = {}
        self.resumed_from = None

    # -- scene and hooks
    def _register_hooks(self):
        from yade import O
        self.sc.surface = find_engine("surface")
        pyhooks.HOOKS["compression_control"] = self._control
        pyhooks.HOOKS["compression_record"] = self._record
        if find_engine("compression_control") is None:
            O.engines = O.engines + [
                pyhooks.runner("compression_control", self._control, iter_period=self.inputs.control_every),
                pyhooks.runner("compression_record", self._record, iter_period=self.inputs.record_every)]

    def _start(self):
        from yade import O
        saved = checkpoint.latest(self.checkpoint_dir, self.key()) if self.checkpoint_dir else None
        self.sc = build(self.inputs, self.smp)    # ids are deterministic: rebuild to know them
        if saved is not None:
            O.load(saved.scene_file)
            self.rec, self.snaps, self.state = saved.records, saved.snapshots, saved.state
            self.resumed_from = O.iter
        else:
            plane = O.bodies[self.sc.plane_id]
            self.state = dict(z0=plane.state.pos[2], speed=self._target_speed(self.smp.preload), done=False,
                              next_snapshot=0, wall_s=0.0)
            plane.state.vel = (0, 0, -self.state["speed"])
        self._register_hooks()

    def key(self):
        """Identity of the run for checkpoints: the inputs and the sample file."""
        d = asdict(self.inputs)
        d["sample_positions_sum"] = float(np.sum(self.smp.positions))
        return d

    # -- plane control
    def _pressure(self, force):
        return max(force, self.smp.preload) / self.area

    def _target_speed(self, force):
        from yade import O
        h = O.bodies[self.sc.plane_id].state.pos[2]
        return plane_speed(self.inputs.inertial, h, self._pressure(force), self.sand.density, self.d43)

    def path(self):
        from yade import O
        return self.state["z0"] - O.bodies[self.sc.plane_id].state.pos[2]

    def _control(self):
        from yade import O
        plane = O.bodies[self.sc.plane_id]
        force = O.forces.f(self.sc.plane_id)[2]
        path = self.path()
        target = self.inputs.loading_path
        snaps = self.inputs.snapshots
        k = self.state["next_snapshot"]
        if k < len(snaps) and path >= snaps[k] * target * (1 - 1e-9):
            self._snapshot(path)
            self.state["next_snapshot"] = k + 1
        if path >= target * (1 - 1e-9):
            plane.state.vel = (0, 0, 0)
            if self.state["next_snapshot"] >= len(snaps):
                self.state["done"] = True
                self._record()
                O.pause()
            return
        speed = min(self._target_speed(force), 1.1 * self.state["speed"])
        remaining = target - path
        span = O.dt * self.inputs.control_every
        if speed * span > remaining:          # land on the target within this period
            speed = remaining / span
        self.state["speed"] = speed
        plane.state.vel = (0, 0, -speed)

    # -- records
    def floor_force(self):
        """Downward force of the grains on the surface (grid spheres or floor wall) [N]."""
        from yade import O
        return -sum(O.forces.f(i)[2] for i in self.surface_ids())

    def _record(self):
        from yade import O
        force = O.forces.f(self.sc.plane_id)[2]
        surface = self.sc.surface
        h = O.bodies[self.sc.plane_id].state.pos[2]
        speed = -O.bodies[self.sc.plane_id].state.vel[2]
        values = dict(iteration=O.iter, time=O.time, path=self.path(), force=force, floor_force=self.floor_force(),
                      indentation_volume=surface.indentationVolume if surface is not None else 0.0,
                      yield_area=surface.yieldArea if surface is not None else 0.0, speed=speed, dt=O.dt,
                      inertial_number=speed / h * self.d43 * math.sqrt(self.sand.density / self._pressure(force)))
        for k, v in values.items():
            self.rec[k].append(v)

    def surface_ids(self):
        """Body ids of the surface: the grid spheres, or the floor wall of the plane mode."""
        return self.sc.grid_ids if self.sc.floor_id is None else [self.sc.floor_id]

    def contacts(self):
        """(per-surface-body contact counts, normal angles [deg]) now."""
        return granular_stats.surface_contacts(self.surface_ids(), self.sc.grain_ids)

    def _snapshot(self, path):
        counts, angles = self.contacts()
        inside = self.sc.inside if self.sc.floor_id is None else None
        self.snaps["path"].append(path)
        self.snaps["contacts_hist"].append(granular_stats.contacts_histogram(counts, inside).tolist())
        self.snaps["angle_hist"].append(granular_stats.angle_histogram(angles).tolist())
        self.snaps["n_contacts"].append(int(counts.sum()))
        depth = rule.surface_state(self.sc.surface).plastic_disp if self.sc.surface is not None \
            else np.zeros(len(self.sc.grid_ids))
        self.snaps["depth"].append(np.asarray(depth).tolist())

    # -- running
    def run(self):
        """Advance to the end of the loading path; returns self."""
        from yade import O
        self._start()
        chunk = min(2000, self.checkpoint_every)   # progress is checked between chunks
        t_start, t_last, it_last, path_last = time.time(), time.time(), O.iter, self.path()
        self.wall_start_iter = O.iter
        self.state.setdefault("last_checkpoint", O.iter)
        while not self.state["done"]:
            if O.iter - self.wall_start_iter > self.inputs.max_steps:
                raise RuntimeError(f"compression did not reach the loading path in {self.inputs.max_steps} steps")
            t_chunk = time.time()
            O.run(chunk, True)
            self.state["wall_s"] += time.time() - t_chunk
            if self.checkpoint_dir and not self.state["done"] and \
                    O.iter - self.state["last_checkpoint"] >= self.checkpoint_every:
                self.state["last_checkpoint"] = O.iter
                checkpoint.write_and_reload(self.checkpoint_dir, self.key(), self.rec, self.snaps, self.state)
                self._register_hooks()
            now = time.time()
            if self.progress and (now - t_last >= self.progress_every_s or self.state["done"]):
                path = self.path()
                rate = (O.iter - it_last) / max(now - t_last, 1e-9)
                path_rate = (path - path_last) / max(now - t_last, 1e-9)
                left = (self.inputs.loading_path - path) / path_rate if path_rate > 0 else float("nan")
                self.progress(dict(iteration=O.iter, path=path, fraction=path / self.inputs.loading_path,
                                   force=self.rec["force"][-1] if self.rec["force"] else 0.0,
                                   indentation_volume=self.rec["indentation_volume"][-1] if self.rec["force"] else 0.0,
                                   steps_per_s=rate, eta_s=left, elapsed_s=now - t_start))
                t_last, it_last, path_last = now, O.iter, path
        return self

    def results(self):
        """(datasets, groups, scalars) for h5out.write_results."""
        from yade import O
        datasets = {k: np.array(v) for k, v in self.rec.items()}
        datasets.update(grid_x=self.sc.grid_xy[:, 0], grid_y=self.sc.grid_xy[:, 1],
                        grid_inside=self.sc.inside.astype(np.int8))
        snaps = {"path": np.array(self.snaps["path"]), "contacts_hist": np.array(self.snaps["contacts_hist"]),
                 "angle_hist": np.array(self.snaps["angle_hist"]), "n_contacts": np.array(self.snaps["n_contacts"]),
                 "depth": np.array(self.snaps["depth"]).reshape(len(self.snaps["path"]), -1),
                 "angle_edges_deg": granular_stats.ANGLE_EDGES}
        scalars = dict(area_per_sphere=self.sc.area_per_sphere, n_grains=len(self.sc.grain_ids),
                       n_grid_spheres=len(self.sc.grid_ids), steps=O.iter, simulated_time=O.time,
                       d43=self.d43, box=self.smp.box, preload=self.smp.preload, sand=self.smp.sand,
                       sample_preset=self.smp.preset, sample_seed=self.smp.seed,
                       sample_file=os.path.basename(self.smp.path),
                       resumed_from_iteration=-1 if self.resumed_from is None else self.resumed_from,
                       wall_time_s=self.state["wall_s"])
        return datasets, {"snapshots": snaps}, scalars


def inputs_dict(inputs, smp):
    """The inputs as a flat dict with the sample's provenance (sand, preset, seed, file)."""
    d = asdict(inputs)
    d["snapshots"] = list(inputs.snapshots)
    d.update(sand=smp.sand, sample_preset=smp.preset, sample_seed=smp.seed, sample_box=smp.box,
             sample_preload=smp.preload, sample_plane_z=smp.plane_z, n_grains=len(smp.radii))
    return d
