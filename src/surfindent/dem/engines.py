"""The engine list shared by every scenario: Hertz-Mindlin contacts, masks, surface rule(s).

Walls and facets are planes in Hertz's sense (infinite radius, ``hertzian=True``). Order of a step:
reset forces, collide, contact forces (InteractionLoop), time stepper (from the stiffness of this step's
contacts), flow rule of each surface (needs this step's forces and the time step the integrator will
use: it records and applies dt * flow speed), integrate."""
import math
from typing import TYPE_CHECKING, Optional, Sequence

from . import masks

if TYPE_CHECKING:   # for annotations only: YADE is imported inside the functions that use it
    import yade.wrapper


def engines(surface_engines: Sequence["yade.wrapper.Engine"] = (), gravity: Sequence[float] = (0.0, 0.0, 0.0),
            restitution: float = None, damping: float = 0.0, verlet_dist: float = -0.5,
            extra_after_newton: Sequence["yade.wrapper.Engine"] = (),
            time_stepper: "yade.wrapper.Engine" = None) -> list:
    """YADE engine list (for ``O.engines``), in this order: ForceResetter; the collider (``verlet_dist`` [m],
    negative: a fraction of the smallest sphere radius); the InteractionLoop (Hertz-Mindlin, normal
    restitution e_n = ``restitution`` by its viscous damping, None: elastic); ``time_stepper`` (e.g.
    :func:`time_stepper`; None: a fixed O.dt); the flow rules ``surface_engines`` (``Surface.engine``), in
    order; NewtonIntegrator (``gravity`` [m/s²], numerical ``damping``, 0 for physics); ``extra_after_newton``."""
    from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Wall_Aabb,
                              Bo1_Facet_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom,
                              Ig2_Wall_Sphere_ScGeom, Ig2_Facet_Sphere_ScGeom,
                              Ip2_FrictMat_FrictMat_MindlinPhys, Law2_ScGeom_MindlinPhys_Mindlin,
                              NewtonIntegrator)
    ip2 = Ip2_FrictMat_FrictMat_MindlinPhys() if restitution is None else \
        Ip2_FrictMat_FrictMat_MindlinPhys(en=restitution)
    return [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb(), Bo1_Facet_Aabb()],
                              avoidSelfInteractionMask=masks.NO_SELF, verletDist=verlet_dist,
                              label="collider"),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom(hertzian=True),
                         Ig2_Facet_Sphere_ScGeom(hertzian=True)],
                        [ip2], [Law2_ScGeom_MindlinPhys_Mindlin()], label="contacts"),
        *([time_stepper] if time_stepper is not None else []),
        *surface_engines,
        NewtonIntegrator(gravity=gravity, damping=damping, label="newton"),
        *extra_after_newton,
    ]


def time_stepper(dt_safety: float, dt_max: float, interval: int = 10) -> "yade.wrapper.GlobalStiffnessTimeStepper":
    """GlobalStiffnessTimeStepper: the time step from the contact stiffnesses, safety coefficient ``dt_safety``
    in (0, 1], ``dt_max`` its upper bound and default [s] (e.g. YADE's PWaveTimeStep), updated every
    ``interval`` steps."""
    from yade.wrapper import GlobalStiffnessTimeStepper
    return GlobalStiffnessTimeStepper(timestepSafetyCoefficient=dt_safety, maxDt=dt_max, defaultDt=dt_max,
                                      timeStepUpdateInterval=interval, label="timestepper")


def find_engine(label: str) -> Optional["yade.wrapper.Engine"]:
    """The engine of the current scene with this label, or None."""
    from yade import O
    for e in O.engines:
        if getattr(e, "label", "") == label:
            return e
    return None


def sand_engines(surface_engines: Sequence["yade.wrapper.Engine"] = (), restitution: float = None,
                 damping: float = 0.0, hertz: bool = True, release_speed: float = 0.0, verlet_dist: float = -0.5,
                 time_stepper: "yade.wrapper.Engine" = None,
                 extra_after_newton: Sequence["yade.wrapper.Engine"] = (), steel_id: int = None,
                 steel_friction: float = None, sand_contacts: str = "plain",
                 rolling_resistance: float = 0.0, steel_rolling: bool = False) -> list:
    """Engine list of a scene whose grains are SandMat (crushing), in the order of :func:`engines`:
    sand-sand contacts by the plugin's sand law, everything with steel (sand-steel, steel-steel) by
    Hertz-Mindlin with the normal restitution e_n = ``restitution`` (None: elastic) and no tangential
    viscous damping (e_s = 1): YADE's default e_s = e_n gives each contact a damping ratio reckoned with
    the grain's mass, so a grain pressed onto many grid spheres was overdamped in rotation, and the
    explicit step went unstable at a step GlobalStiffnessTimeStepper judged safe (a 1.54 mm grain
    squeezed between rigid grids at dt_safety 0.5: 2,480 J dissipated of 1.45 J of work; with e_s = 1,
    or at a fifth of the step, the books close within 0.4 %; docs/validation.md). Contacts between two
    ``steel_id`` bodies (the plates' spheres, both moved by the flow rule) are elastic: a viscous force
    there would only add to the plates' loads. ``damping``: NewtonIntegrator's numerical damping
    (the sand law has no viscous damping). ``hertz``: Hertz-Mindlin elasticity of the sand-sand contacts
    (the paper's); False: linear (YADE's cohesive-frictional law's stiffness). ``release_speed``: speed at
    which the sand contacts' rest overlaps shrink [m/s] (0: they stay until a contact opens).
    ``steel_friction``: friction coefficient of the contacts between two ``steel_id`` bodies [-] (None: the
    smaller of the two materials', the steel's own); every other pair takes the smaller of its two.
    ``sand_contacts``: "plain", the sand law's SandPhys (no viscous damping, no rolling resistance); "damped",
    its DampedSandPhys: the sand-sand contacts get ``restitution`` too (None: elastic), a rolling resistance
    ``rolling_resistance`` (eta, 0: free rolling) and a shear force that falls with its stiffness.
    ``steel_rolling``: the sand-steel contacts resist rolling too, with the same eta (the plugin's
    Law2_ScGeom_MindlinPhys_SandSteel around the Hertz-Mindlin law; lever eta times the fragment's radius);
    False: YADE's Hertz-Mindlin law alone, free rolling on the plates."""
    from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Wall_Aabb,
                              InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
                              Ip2_FrictMat_FrictMat_MindlinPhys, Ip2_SandMat_SandMat_SandPhys,
                              Ip2_SandMat_SandMat_DampedSandPhys,
                              Law2_ScGeom_MindlinPhys_Mindlin, Law2_ScGeom_MindlinPhys_SandSteel,
                              Law2_ScGeom_SandPhys_Sand, NewtonIntegrator)
    from yade.wrapper import MatchMaker
    if restitution is None:
        mindlin = Ip2_FrictMat_FrictMat_MindlinPhys()
    else:
        steel = [] if steel_id is None else [(steel_id, steel_id, 1.0)]
        mindlin = Ip2_FrictMat_FrictMat_MindlinPhys(en=MatchMaker(matches=steel, algo="val", val=restitution),
                                                    es=MatchMaker(algo="val", val=1.0))
    if steel_friction is not None:
        if steel_id is None:
            raise ValueError("sand_engines: steel_friction needs steel_id")
        mindlin.frictAngle = MatchMaker(matches=[(steel_id, steel_id, math.atan(steel_friction))], algo="min")
    if sand_contacts == "damped":
        sand = Ip2_SandMat_SandMat_DampedSandPhys(en=1.0 if restitution is None else restitution,
                                                  hertz=hertz, rollingResistance=rolling_resistance)
    elif sand_contacts == "plain" and rolling_resistance == 0:
        sand = Ip2_SandMat_SandMat_SandPhys()
    else:
        raise ValueError(f"sand_engines: sand_contacts must be 'plain' or 'damped' (rolling resistance needs "
                         f"'damped'), got {sand_contacts!r} with rolling_resistance {rolling_resistance:g}")
    steel_law = Law2_ScGeom_MindlinPhys_Mindlin(calcEnergy=True)
    if steel_rolling:
        if sand_contacts != "damped":
            raise ValueError("sand_engines: steel_rolling needs sand_contacts 'damped'")
        steel_law = Law2_ScGeom_MindlinPhys_SandSteel(mindlin=steel_law, rollingResistance=rolling_resistance)
    return [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], avoidSelfInteractionMask=masks.NO_SELF,
                              verletDist=verlet_dist, label="collider"),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom(hertzian=True)],
                        [sand, mindlin],
                        [Law2_ScGeom_SandPhys_Sand(hertz=hertz, releaseSpeed=release_speed),
                         steel_law],
                        label="contacts"),
        *([time_stepper] if time_stepper is not None else []),
        *surface_engines,
        NewtonIntegrator(damping=damping, label="newton"),
        *extra_after_newton,
    ]
