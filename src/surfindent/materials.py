"""Hertz-Mindlin material parameters of the spec (SI units) and their YADE materials.

Friction is given as a coefficient mu; YADE's FrictMat takes the angle atan(mu), and a
contact uses the smaller of its two materials' angles.
"""
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Material:
    """young E [Pa], poisson nu [-], friction coefficient mu [-], density rho [kg/m³]."""
    name: str
    young: float
    poisson: float
    friction: float
    density: float

    def __post_init__(self):
        if not (self.young > 0 and 0 <= self.poisson < 0.5 and self.friction >= 0 and self.density > 0):
            raise ValueError(f"material {self.name}: need E > 0, 0 <= nu < 0.5, mu >= 0, rho > 0")

    def yade(self):
        """A new YADE FrictMat with these parameters, labelled with the name."""
        from yade.wrapper import FrictMat
        return FrictMat(young=self.young, poisson=self.poisson, frictionAngle=math.atan(self.friction),
                        density=self.density, label=self.name)


# Table 1 (sphere impact): indenter and grid
IMPACT_STEEL = Material("impact_steel", 400e9, 0.3, 0.5, 8000.0)
