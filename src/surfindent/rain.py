"""A small scene that makes many surface spheres yield: a layer of grains shot at a grid.

Used by the demo, the engine benchmark and the engine tests. No gravity; grains start
just clear of the surface and move towards it (down onto a bottom plate, up onto a top
plate) at ``speed``. Seeded: the same arguments give the same scene.
"""
import itertools
from dataclasses import dataclass, field

import numpy as np

from . import engine as rule
from . import masks, scene
from .grid import GridSpec, add_grid
from .materials import GB_SAND, STEEL


@dataclass
class RainScene:
    grid_ids: list
    grain_ids: list
    area_per_sphere: float
    surface: object = None          # the rule's engine, None for a rigid grid
    normal: tuple = field(default=rule.BOTTOM)


def build(rs=0.15e-3, ov=2.0, size=3e-3, grain_radius=0.1e-3, speed=10.0, hardness=0.02e9,
          facing="up", implementation="cpp", rigid=False, seed=1, dt_safety=0.3, layers=1):
    """Reset YADE's current scene (only that one) and build a grid of ``size`` x ``size`` [m] with one layer of grains.

    rs, ov: grid (m, -); grain_radius [m] (radii drawn uniformly within +-10 %);
    speed [m/s] towards the surface; hardness [Pa]; facing: 'up' (bottom plate) or 'down';
    layers: number of grain layers, stacked 2.2 grain radii apart;
    implementation: 'cpp' or 'reference'; rigid: no flow rule (elastic grid).
    O.dt = dt_safety * PWaveTimeStep.
    """
    from yade import O, utils
    O.resetThisScene()
    spec = GridSpec(rs=rs, ov=ov, L=size, W=size, top_z=0.0, facing=facing)
    steel = STEEL.yade()
    grain = GB_SAND.yade()
    O.materials.append([steel, grain])
    grid_ids, props = add_grid(spec, material=steel)
    normal = (0.0, 0.0, spec.inward_sign)

    rng = np.random.default_rng(seed)
    pitch = 2.2 * grain_radius
    n = int(size / pitch)
    xs = (np.arange(n) + 0.5) * pitch
    bodies = []
    for layer, x, y in itertools.product(range(layers), xs, xs):
        r = grain_radius * rng.uniform(0.9, 1.1)
        gap = grain_radius * rng.uniform(0.002, 0.05) + layer * pitch
        z = -spec.inward_sign * (r + gap)      # just clear of the free face
        jitter = rng.uniform(-0.05, 0.05, 2) * grain_radius
        b = utils.sphere((x + jitter[0], y + jitter[1], z), r, material=grain, mask=masks.GRAIN)
        b.state.vel = tuple(speed * c for c in normal)
        bodies.append(b)
    grain_ids = list(O.bodies.append(bodies))

    surface = None if rigid else rule.surface_engine(grid_ids, hardness, props.a_s, normal,
                                                     label="surface", implementation=implementation)
    O.engines = scene.engines([surface] if surface is not None else [], restitution=0.5)
    O.dt = dt_safety * utils.PWaveTimeStep()
    return RainScene(grid_ids, grain_ids, props.a_s, surface, normal)
