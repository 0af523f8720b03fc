"""Pure-Python implementation of the adapted flow rule (spec eqs. 7-9).

The same rule as the C++ ``SurfaceIndentationEngine``, written independently with YADE's
Python API: a slow fallback where the plugin cannot be built, and the reference that checks
the plugin (ABI guard). Run it from a ``PyRunner`` placed where the C++ engine would be
(after InteractionLoop, before NewtonIntegrator); ``engine.surface_engine(...,
implementation="reference")`` does that.

Sign convention: ``normal`` is the inward unit normal of the surface ((0,0,-1) for a bottom
plate with its free face up). The load of a sphere is its total force projected on it
(positive when pressed into the surface); displacements are positive inward.
"""
import numpy as np

# The rules of the current scene, by label (read by engine.surface_state).
ACTIVE = {}


def check_inputs(hardness, area_per_sphere, normal):
    """Raise ValueError for the inputs the C++ engine also refuses."""
    if not (np.isfinite(hardness) and hardness > 0):
        raise ValueError(f"hardness must be a finite value > 0 [Pa], got {hardness}")
    if not (np.isfinite(area_per_sphere) and area_per_sphere > 0):
        raise ValueError(f"area_per_sphere must be a finite value > 0 [m²], got {area_per_sphere}")
    n = np.asarray(normal, dtype=float)
    if n.shape != (3,) or sorted(np.abs(n)) != [0.0, 0.0, 1.0]:
        raise ValueError(f"normal must be a unit vector along a coordinate axis, got {tuple(normal)}")


class ReferenceRule:
    """State and step of the flow rule for one surface (one plate).

    Attributes after each step, one entry per id: ``plastic_disp`` [m] (>= 0, inward),
    ``yield_flags`` (0/1), ``load`` [N]; and ``num_yielding``, ``indentation_volume`` [m³],
    ``yield_area`` [m²], ``plastic_work`` [J].
    """

    def __init__(self, ids, hardness, area_per_sphere, normal=(0, 0, -1), label="surface",
                 plate_velocity=(0.0, 0.0, 0.0)):
        check_inputs(hardness, area_per_sphere, normal)
        self.ids = [int(i) for i in ids]
        self.hardness = float(hardness)
        self.area_per_sphere = float(area_per_sphere)
        self.normal = tuple(float(c) for c in normal)
        self.label = label
        self.plate_velocity = tuple(float(c) for c in plate_velocity)
        n = len(self.ids)
        self.plastic_disp = np.zeros(n)
        self.yield_flags = np.zeros(n, dtype=int)
        self.load = np.zeros(n)
        self.num_yielding = 0
        self.indentation_volume = 0.0
        self.yield_area = 0.0
        self.plastic_work = 0.0
        self._checked = False

    def _check_ids(self, O):
        for i in self.ids:
            if i < 0 or i >= len(O.bodies):
                raise ValueError(f"body id {i} does not exist")
            b = O.bodies[i]
            if b is None:
                continue
            if b.shape.__class__.__name__ != "Sphere":
                raise ValueError(f"body {i} is not a sphere ({b.shape.__class__.__name__})")
            if b.dynamic:
                raise ValueError(f"body {i} is dynamic; surface spheres must be fixed (dynamic=False)")
        self._checked = True

    def step(self):
        """Apply the rule once, for the current step's forces (YADE's O).

        Every sphere's velocity is set to plate_velocity plus its plastic flow speed along
        the normal; NewtonIntegrator then moves it.
        """
        from yade import O, Vector3
        if not self._checked:
            self._check_ids(O)
        n = Vector3(*self.normal)
        plate = Vector3(*self.plate_velocity)
        threshold = self.area_per_sphere * self.hardness
        dt = O.dt
        self.num_yielding = 0
        for k, i in enumerate(self.ids):
            b = O.bodies[i]
            if b is None:
                self.yield_flags[k] = 0
                self.load[k] = 0.0
                continue
            f = O.forces.f(i).dot(n)
            self.load[k] = f
            self.yield_flags[k] = int(f > threshold)
            flowed = 0.0
            if self.yield_flags[k]:
                self.num_yielding += 1
                for intr in O.interactions.withBody(i):  # real interactions only
                    other = O.bodies[intr.id2 if intr.id1 == i else intr.id1]
                    if other is not None:
                        flowed = max(flowed, (other.state.vel - plate).dot(n))
                dz = dt * flowed
                self.plastic_disp[k] += dz
                self.plastic_work += f * dz
            b.state.vel = plate + flowed * n
        self.yield_area = self.area_per_sphere * self.num_yielding
        self.indentation_volume = self.area_per_sphere * float(self.plastic_disp.sum())
