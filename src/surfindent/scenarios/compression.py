"""Granular compression of a sand sample on the indentable surface (docs/model.md §5.3).

The scene (:mod:`surfindent.scenarios.compression_scene`): the prepared sample in its box on the grid or
a smooth plane; the plane that compacted it starts where it stopped and moves down by the loading path.
Modes: ``plastic`` (flow rule, hardness H), ``elastic`` (rigid grid), ``plane`` (smooth floor).

Loading speed (quasi-static criterion): the plane moves at the speed that keeps the inertial number
I = gamma_dot d sqrt(rho/P) at ``inertial`` (default 2e-3: halving it to 1e-3 changes the final force and
I_V by < 0.5 %, measured on the small and on the full sample; docs/validation.md, "Granular
compression"), with gamma_dot = v/h (h: plane height above the floor), d the mass-weighted mean diameter
d[4,3] and P = max(plane force, preload)/box area; it is updated every ``control_every`` steps and may
grow by at most 10 % per update. Time step: GlobalStiffnessTimeStepper (stiffness of the actual
contacts, safety ``dt_safety``), capped by YADE's PWaveTimeStep.

Sign conventions: path = downward plane displacement from its start [m] (>= 0); force = upward force of
the grains on the plane [N] (>= 0 in compression); floor force = downward force of the grains on the
surface [N].

Long runs write checkpoints (:mod:`surfindent.dem.checkpoint`); restarted with the same inputs, a run
resumes from the last one. With the reference rule, its state goes into the checkpoint too (a scene file
does not hold it)."""
import math
import os
from dataclasses import asdict
from typing import TYPE_CHECKING

import numpy as np

from ..dem import checkpoint, hooks, vtk_output
from ..dem.contacts import overlap_ratios, surface_contacts
from ..dem.run_loop import CheckpointedRun, Hook, append_record
from ..io.hdf5 import RunResult
from ..io.readers import read_sample
from ..models import granular
from ..models.granular import plane_speed, volume_mean_diameter
from ..models.inputs import units_of
from ..models.materials import SANDS
from .compression_scene import MODES, CompressionInputs, Scene, build, inputs_dict

if TYPE_CHECKING:   # for annotations only
    from ..io.checkpoint_files import Checkpoint

RECORDED = ("iteration", "time", "path", "force", "floor_force", "indentation_volume", "yield_area",
            "speed", "dt", "inertial_number")
# every stats_every steps: solid fraction of the layer (grain volume / (box area x plane
# height above the original surface)) and the largest and 80th-percentile overlap ratio
# (overlap / smaller radius) of the grain-grain and grain-grid contacts
PATH_STATS = ("iteration", "path", "solid_fraction", "overlap_grain_grain_max", "overlap_grain_grain_p80",
              "overlap_grain_surface_max", "overlap_grain_surface_p80")
UNITS = dict(iteration="-", time="s", path="m", force="N", floor_force="N", indentation_volume="m^3",
             yield_area="m^2", speed="m/s", dt="s", inertial_number="-")


class Compression(CheckpointedRun):
    """One compression run: scene, plane control, records, snapshots, checkpoints.

    :meth:`run` (:class:`~surfindent.dem.run_loop.CheckpointedRun`) builds the scene (or resumes from
    ``checkpoint_dir``; None: no checkpoints) and advances until the loading path is reached, in chunks of at
    most ``checkpoint_every`` steps (a whole number >= 1, else ValueError:
    :func:`~surfindent.dem.checkpoint.check_interval`); :meth:`result` gives what the file stores.
    ``progress`` is called with a dict (iteration, path [m], fraction, force [N], indentation_volume [m³],
    steps_per_s, eta_s, elapsed_s) every ``progress_every_s`` [s] and at the end; ``probe(surface)`` after
    every step (plastic mode; for studies, not with checkpoints: a resumed run has no probe). ``vtk``: VTK
    files for ParaView (:mod:`surfindent.dem.vtk_output`) every ``vtk.every`` steps and at the end, the plate
    ``grid``, the grains the sample's; not part of the checkpoint key: a run resumes with or without it.

    After :meth:`run` starts: ``sc`` the built :class:`Scene`, ``resumed_from`` the step the run resumed
    from (or None), ``vtk_output`` the VTK writer (with ``vtk``)."""

    def __init__(self, inputs: CompressionInputs, checkpoint_dir: str = None, checkpoint_every: int = 20_000,
                 progress=None, progress_every_s: float = 30.0, probe=None, vtk: vtk_output.VtkRequest = None):
        super().__init__("compression", checkpoint_dir, checkpoint_every, progress, progress_every_s,
                         max_steps=inputs.max_steps)
        self.inputs = inputs
        self.vtk = vtk
        self.smp = read_sample(inputs.sample)
        self.sand = SANDS[self.smp.sand]
        self.d43 = volume_mean_diameter(self.smp.radii)
        self.area = self.smp.box**2
        self.probe = probe
        self.rec = {k: [] for k in RECORDED}
        self.snaps = {"path": [], "contacts_hist": [], "angle_hist": [], "projected_hist": [], "n_contacts": [],
                      "depth": [], "stats": {k: [] for k in PATH_STATS}}
        self.grain_volume = float(np.sum(4.0 / 3.0 * math.pi * self.smp.radii**3))
        self._reported_path = None

    # -- the run's parts (surfindent.dem.run_loop)
    def setup(self, resuming: bool) -> None:
        """Build the scene (also when resuming: its ids are deterministic, rebuilt to know them)."""
        self.sc = build(self.inputs, self.smp)
        if self.vtk is not None:
            plates = [vtk_output.Plate("grid", self.sc.grid_ids, self.sc.surface)] if self.sc.grid_ids else []
            self.vtk_output = vtk_output.VtkOutput(self.vtk, plates, lambda: self.sc.grain_ids)

    def start(self) -> None:
        """The plane starts at the speed of the preload."""
        from yade import O
        plane = O.bodies[self.sc.plane_id]
        self.state = dict(z0=plane.state.pos[2], speed=self._target_speed(self.smp.preload), done=False,
                          next_snapshot=0, wall_s=0.0)
        plane.state.vel = (0, 0, -self.state["speed"])
        self._reported_path = 0.0

    def resume(self, saved: "Checkpoint") -> None:
        """Records, snapshots and state of the checkpoint."""
        self.rec, self.snaps, self.state = saved.records, saved.snapshots, saved.state
        self._reported_path = self.path()

    def hooks(self) -> list:
        """Plane control, records, path statistics (and the probe, if any)."""
        inputs = self.inputs
        declared = [Hook("compression_control", self._control, inputs.control_every),
                    Hook("compression_record", self._record, inputs.record_every),
                    Hook("compression_stats", self._path_stats, inputs.stats_every, first_step=False)]
        if self.probe is not None and self.sc.surface is not None:
            declared.append(Hook("compression_probe", lambda: self.probe(self.sc.surface)))
        return declared

    def surfaces(self) -> list:
        """The grid's surface (none for a rigid grid or the plane)."""
        return [self.sc.surface] if self.sc.surface is not None else []

    def checkpoint_records(self) -> tuple:
        """The records and snapshots."""
        return self.rec, self.snaps

    def stuck(self) -> str:
        """The message past max_steps."""
        return f"compression did not reach the loading path in {self.inputs.max_steps} steps"

    def report(self, timing: dict) -> None:
        """Progress (``timing`` as :meth:`~surfindent.dem.run_loop.CheckpointedRun.report`): the path, its
        fraction, force, I_V and the time left at the path's rate since the last report."""
        path = self.path()
        path_rate = (path - self._reported_path) / timing["seconds"]
        self._reported_path = path
        left = (self.inputs.loading_path - path) / path_rate if path_rate > 0 else float("nan")
        self.progress(dict(iteration=timing["iteration"], path=path, fraction=path / self.inputs.loading_path,
                           force=self.rec["force"][-1] if self.rec["force"] else 0.0,
                           indentation_volume=self.rec["indentation_volume"][-1] if self.rec["force"] else 0.0,
                           steps_per_s=timing["steps_per_s"], eta_s=left, elapsed_s=timing["elapsed_s"]))

    def key(self) -> dict:
        """Identity of the run for checkpoints: the inputs, the sample file and the scene layout
        (:func:`~surfindent.dem.checkpoint.scene_layout`)."""
        d = asdict(self.inputs)
        d["sample_positions_sum"] = float(np.sum(self.smp.positions))
        d["scene_layout"] = checkpoint.scene_layout()
        return d

    # -- plane control
    def _pressure(self, force):
        return max(force, self.smp.preload) / self.area

    def _target_speed(self, force):
        from yade import O
        h = O.bodies[self.sc.plane_id].state.pos[2]
        return plane_speed(self.inputs.inertial, h, self._pressure(force), self.sand.density, self.d43)

    def path(self) -> float:
        """Loading path so far: downward plane displacement from its start [m]."""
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
                hooks.stop_after_this_step()
            return
        speed = min(self._target_speed(force), 1.1 * self.state["speed"])
        remaining = target - path
        span = O.dt * self.inputs.control_every
        if speed * span > remaining:          # land on the target within this period
            speed = remaining / span
        self.state["speed"] = speed
        plane.state.vel = (0, 0, -speed)

    # -- records
    def floor_force(self) -> float:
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
                      indentation_volume=surface.indentation_volume if surface is not None else 0.0,
                      yield_area=surface.yield_area if surface is not None else 0.0, speed=speed, dt=O.dt,
                      inertial_number=speed / h * self.d43 * math.sqrt(self.sand.density / self._pressure(force)))
        append_record(self.rec, values)

    def _path_stats(self):
        """Solid fraction and overlap ratios now (:data:`PATH_STATS`)."""
        from yade import O
        gg, gs = overlap_ratios(self.sc.grain_ids, self.sc.grid_ids)
        h = O.bodies[self.sc.plane_id].state.pos[2]
        values = dict(iteration=O.iter, path=self.path(), solid_fraction=self.grain_volume / (self.area * h))
        for name, ratios in (("grain_grain", gg), ("grain_surface", gs)):
            values[f"overlap_{name}_max"] = float(ratios.max()) if len(ratios) else 0.0
            values[f"overlap_{name}_p80"] = float(np.percentile(ratios, 80)) if len(ratios) else 0.0
        for k, v in values.items():
            self.snaps["stats"][k].append(v)

    def surface_ids(self) -> list:
        """Body ids of the surface: the grid spheres, or the floor wall of the plane mode."""
        return self.sc.grid_ids if self.sc.floor_id is None else [self.sc.floor_id]

    def contacts(self) -> tuple:
        """(per-surface-body contact counts, normal elevations [deg], projected normal angles
        [deg]) now (:func:`~surfindent.dem.contacts.surface_contacts`)."""
        return surface_contacts(self.surface_ids(), self.sc.grain_ids)

    def _snapshot(self, path):
        counts, angles, projected = self.contacts()
        inside = self.sc.inside if self.sc.floor_id is None else None
        self.snaps["path"].append(path)
        self.snaps["contacts_hist"].append(granular.contacts_histogram(counts, inside).tolist())
        self.snaps["angle_hist"].append(granular.angle_histogram(angles).tolist())
        self.snaps["projected_hist"].append(granular.projected_histogram(projected).tolist())
        self.snaps["n_contacts"].append(int(counts.sum()))
        depth = self.sc.surface.plastic_disp if self.sc.surface is not None else np.zeros(len(self.sc.grid_ids))
        self.snaps["depth"].append(np.asarray(depth).tolist())

    def result(self) -> RunResult:
        """What the run's file holds: the inputs with the sample's provenance; the records (:data:`RECORDED`,
        units :data:`UNITS`); group ``grid`` (x, y [m], inside: 1 for the spheres under the sample box), the
        snapshots and the path statistics (:data:`PATH_STATS`); the facts of the run."""
        from yade import O
        datasets = {k: np.array(v) for k, v in self.rec.items()}
        grid = dict(x=self.sc.grid_xy[:, 0], y=self.sc.grid_xy[:, 1], inside=self.sc.inside.astype(np.int8))
        snaps = {"path": np.array(self.snaps["path"]), "contacts_hist": np.array(self.snaps["contacts_hist"]),
                 "angle_hist": np.array(self.snaps["angle_hist"]), "n_contacts": np.array(self.snaps["n_contacts"]),
                 "depth": np.array(self.snaps["depth"]).reshape(len(self.snaps["path"]), -1),
                 "angle_edges_deg": granular.ANGLE_EDGES,
                 "projected_hist": np.array(self.snaps["projected_hist"]),
                 "projected_edges_deg": granular.PROJECTED_EDGES}
        scalars = dict(area_per_sphere=self.sc.area_per_sphere, n_grains=len(self.sc.grain_ids),
                       n_grid_spheres=len(self.sc.grid_ids), steps=O.iter, simulated_time=O.time,
                       d43=self.d43, box=self.smp.box, preload=self.smp.preload, sand=self.smp.sand,
                       sample_preset=self.smp.preset, sample_seed=self.smp.seed,
                       sample_file=os.path.basename(self.smp.path),
                       resumed_from_iteration=-1 if self.resumed_from is None else self.resumed_from,
                       checkpoint_reload_steps=self.state.get("reload_steps", []),
                       wall_time_s=self.state["wall_s"])
        stats = {k: np.array(v) for k, v in self.snaps["stats"].items()}
        return RunResult(dict(inputs_dict(self.inputs, self.smp), **self.loop_inputs()), units_of(CompressionInputs),
                         datasets,
                         {"grid": grid, "snapshots": snaps, "path_stats": stats}, scalars, UNITS, self.provenance())


__all__ = ["MODES", "RECORDED", "UNITS", "CompressionInputs", "Scene", "Compression", "build", "inputs_dict"]
