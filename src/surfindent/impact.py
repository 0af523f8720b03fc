"""Normal impact of a rigid-ish sphere on the indentable surface (spec section 5).

The indenter (radius R_p, Table 1 steel) starts just above the grid's free face moving
down at V, without gravity. The run ends when it has rebounded (moving up, no contact
left; without gravity a stopped indenter is pushed off by the elastic contact). Recorded every ``record_every`` steps: time, indenter displacement
(positive downward, from the first contact height), contact force on the indenter
(positive upward, i.e. resisting), I_V, A_y, indenter velocity.

Theory (eq. 10, elastic energy neglected): I_V = m V² / (2 H).
"""
import math
from dataclasses import asdict, dataclass

import numpy as np

from . import engine as rule
from . import masks, pyhooks, scene
from .grid import GridSpec, add_grid
from .materials import IMPACT_STEEL


@dataclass(frozen=True)
class ImpactInputs:
    """rs [m], ov [-], velocity V [m/s], hardness H [Pa] (ignored when elastic),
    indenter_radius R_p [m], elastic: rigid grid (no flow rule), plate: edge of the
    square plate [m] (None: sized from theory), dt_safety: fraction of PWaveTimeStep."""
    rs: float = 0.25e-3
    ov: float = 2.0
    velocity: float = 20.0
    hardness: float = 1.7e9
    indenter_radius: float = 0.01
    elastic: bool = False
    plate: float = None
    dt_safety: float = 0.3
    record_every: int = 10
    max_steps: int = 2_000_000

    def __post_init__(self):
        checks = [(self.rs > 0, "rs must be > 0"), (self.ov >= 1, "ov must be >= 1"),
                  (self.velocity > 0, "velocity must be > 0"),
                  (self.elastic or self.hardness > 0, "hardness must be > 0"),
                  (self.indenter_radius > 0, "indenter_radius must be > 0"),
                  (self.plate is None or self.plate > 0, "plate must be > 0"),
                  (0 < self.dt_safety <= 1, "dt_safety must be in (0, 1]"),
                  (self.record_every >= 1, "record_every must be >= 1")]
        for ok, msg in checks:
            if not ok:
                raise ValueError(f"impact: {msg}")

    @property
    def mass(self):
        """Indenter mass [kg]."""
        return 4.0 / 3.0 * math.pi * self.indenter_radius**3 * IMPACT_STEEL.density

    def theory_volume(self):
        """Eq. 10: I_V = m V² / (2H) [m³]."""
        return self.mass * self.velocity**2 / (2.0 * self.hardness)

    def plate_size(self):
        """Plate edge [m]: given, or twice the contact radius sqrt(2 R h) of the ideal
        plastic indent (h from I_V = pi R h², shallow cap) plus 6 grid spacings."""
        if self.plate is not None:
            return self.plate
        volume = self.theory_volume() if not self.elastic else 0.0
        h = math.sqrt(volume / (math.pi * self.indenter_radius)) if volume > 0 else 0.0
        a = math.sqrt(2.0 * self.indenter_radius * h) if h > 0 else 0.1 * self.indenter_radius
        return 2.0 * (1.3 * a + 6.0 * 2.0 * self.rs / self.ov)


def build(inputs):
    """Reset YADE's scene and build grid, indenter and engines. Returns (grid ids,
    indenter id, surface engine or None, area per sphere)."""
    from yade import O, utils
    O.resetThisScene()
    size = inputs.plate_size()
    spec = GridSpec(rs=inputs.rs, ov=inputs.ov, L=size, W=size, x0=-size / 2, y0=-size / 2, top_z=0.0)
    mat = IMPACT_STEEL.yade()
    O.materials.append(mat)
    grid_ids, props = add_grid(spec, material=mat)
    top = max(O.bodies[i].state.pos[2] + O.bodies[i].shape.radius for i in grid_ids)
    ball = utils.sphere((0, 0, top + inputs.indenter_radius * (1 + 1e-6)), inputs.indenter_radius,
                        material=mat, mask=masks.GRAIN)
    ball.state.vel = (0, 0, -inputs.velocity)
    ball_id = O.bodies.append(ball)
    surface = None if inputs.elastic else rule.surface_engine(grid_ids, inputs.hardness, props.a_s,
                                                              rule.BOTTOM, label="surface")
    O.engines = scene.engines([surface] if surface is not None else [])
    O.dt = inputs.dt_safety * utils.PWaveTimeStep()
    return grid_ids, ball_id, surface, props.a_s


def run(inputs, progress=None):
    """Build and run one impact; return a dict of arrays (SI units).

    progress: optional callable(iteration, record dict), called every 1000 records.
    """
    from yade import O
    grid_ids, ball_id, surface, a_s = build(inputs)
    ball = O.bodies[ball_id]
    z_first = ball.state.pos[2]
    rec = {k: [] for k in ("time", "displacement", "force", "indentation_volume", "yield_area", "velocity")}
    status = {"touched": False, "done": False}

    def record():
        st = rule.surface_state(surface) if surface is not None else None
        force = O.forces.f(ball_id)[2]
        rec["time"].append(O.time)
        rec["displacement"].append(z_first - ball.state.pos[2])
        rec["force"].append(force)
        rec["indentation_volume"].append(st.indentation_volume if st else 0.0)
        rec["yield_area"].append(st.yield_area if st else 0.0)
        rec["velocity"].append(ball.state.vel[2])
        status["touched"] |= force != 0.0
        if status["touched"] and force == 0.0 and ball.state.vel[2] >= 0:
            status["done"] = True   # rebounded (or stopped) and free of the surface
            O.pause()
        elif progress and len(rec["time"]) % 1000 == 0:
            progress(O.iter, rec)

    O.engines = O.engines + [pyhooks.runner("impact_recorder", record, iter_period=inputs.record_every)]
    O.run(inputs.max_steps, True)
    if not status["done"]:
        raise RuntimeError(f"impact did not end within {inputs.max_steps} steps")
    out = {k: np.array(v) for k, v in rec.items()}
    xy = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in grid_ids])
    depth = rule.surface_state(surface).plastic_disp if surface is not None else np.zeros(len(grid_ids))
    out.update(x=xy[:, 0], y=xy[:, 1], final_depth=depth, area_per_sphere=a_s, dt=O.dt, steps=O.iter,
               mass=inputs.mass)
    return out


def inputs_dict(inputs):
    d = asdict(inputs)
    d["plate"] = inputs.plate_size()
    d["mass"] = inputs.mass
    return d
