"""Engine list shared by every scenario: Hertz-Mindlin contacts, masks, surface rule(s).

Walls and facets are planes in Hertz's sense (infinite radius, ``hertzian=True``).
Order of a step: reset forces, collide, contact forces (InteractionLoop), flow rule of each
surface (needs this step's forces, moves spheres before integration), integrate.
"""
from . import masks


def engines(surface_engines=(), gravity=(0.0, 0.0, 0.0), restitution=None, damping=0.0,
            verlet_dist=-0.5, extra_after_newton=(), time_stepper=None):
    """YADE engine list with ``surface_engines`` between InteractionLoop and NewtonIntegrator.

    gravity [m/s²]; restitution: normal restitution coefficient e_n of Hertz-Mindlin's
    viscous damping (None: elastic contacts); damping: NewtonIntegrator's numerical damping
    (0 for physics); verlet_dist: InsertionSortCollider.verletDist (negative: fraction of
    the smallest sphere radius); time_stepper: an engine (e.g. GlobalStiffnessTimeStepper)
    run just before NewtonIntegrator, or None for a fixed O.dt.
    """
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
        *surface_engines,
        *([time_stepper] if time_stepper is not None else []),
        NewtonIntegrator(gravity=gravity, damping=damping, label="newton"),
        *extra_after_newton,
    ]
