"""Attach the flow rule to a scene: the C++ ``SurfaceIndentationEngine`` or the Python reference.

Both are created by ``surface_engine`` and read through ``SurfaceState``, so scenarios and
tests do not care which one runs. Put the returned engine in ``O.engines`` after
InteractionLoop and before NewtonIntegrator (``scene.engines`` does it).
"""
from dataclasses import dataclass

import numpy as np

from . import pyhooks, reference

BOTTOM = (0.0, 0.0, -1.0)  # inward normal of a bottom plate, free face up
TOP = (0.0, 0.0, 1.0)      # inward normal of a top plate, free face down


def plugin_available():
    """True when YADE has loaded the SurfaceIndentationEngine plugin."""
    import yade.wrapper
    return hasattr(yade.wrapper, "SurfaceIndentationEngine")


def surface_engine(ids, hardness, area_per_sphere, normal=BOTTOM, label="surface",
                   implementation="cpp"):
    """Engine applying the flow rule to the spheres ``ids``.

    hardness [Pa], area_per_sphere [m²], normal: inward unit normal along an axis.
    implementation: "cpp" (the plugin) or "reference" (pure Python, slow).
    Raises ValueError on bad input, RuntimeError if "cpp" is asked for but not loaded.
    """
    reference.check_inputs(hardness, area_per_sphere, normal)
    from yade import O
    for i in ids:
        if i < 0 or i >= len(O.bodies) or O.bodies[i] is None:
            raise ValueError(f"body id {i} does not exist")
    if implementation == "cpp":
        if not plugin_available():
            raise RuntimeError("the SurfaceIndentationEngine plugin is not loaded: build it "
                               "(./run.sh build) and run with its YADE_PREFIX, or install it")
        from yade.wrapper import SurfaceIndentationEngine
        return SurfaceIndentationEngine(ids=list(ids), hardness=hardness, areaPerSphere=area_per_sphere,
                                        normal=normal, label=label)
    if implementation == "reference":
        rule = reference.ReferenceRule(ids, hardness, area_per_sphere, normal, label)
        reference.ACTIVE[label] = rule
        return pyhooks.runner(label, rule.step)
    raise ValueError(f"implementation must be 'cpp' or 'reference', got {implementation!r}")


@dataclass
class SurfaceState:
    """Snapshot of one surface's rule state (units: m, N, m³, m², J)."""
    plastic_disp: np.ndarray
    yield_flags: np.ndarray
    load: np.ndarray
    num_yielding: int
    indentation_volume: float
    yield_area: float
    plastic_work: float


def surface_state(engine):
    """Read the state of an engine made by ``surface_engine`` (either implementation)."""
    if engine.__class__.__name__ == "SurfaceIndentationEngine":
        return SurfaceState(np.array(engine.plasticDisp), np.array(engine.yieldFlags, dtype=int),
                            np.array(engine.load), engine.numYielding, engine.indentationVolume,
                            engine.yieldArea, engine.plasticWork)
    rule = reference.ACTIVE[engine.label]
    return SurfaceState(rule.plastic_disp.copy(), rule.yield_flags.copy(), rule.load.copy(),
                        rule.num_yielding, rule.indentation_volume, rule.yield_area, rule.plastic_work)
