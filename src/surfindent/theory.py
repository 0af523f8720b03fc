"""Closed-form references (SI units) the simulations are compared with."""
import math


def effective_modulus(young1, poisson1, young2, poisson2):
    """E* with 1/E* = (1 - nu1²)/E1 + (1 - nu2²)/E2 [Pa] (as YADE's Hertz-Mindlin law)."""
    return 1.0 / ((1 - poisson1**2) / young1 + (1 - poisson2**2) / young2)


def hertz_impact(mass, radius, e_star, velocity):
    """Elastic normal impact of a sphere (mass [kg], radius [m]) on a rigidly held
    half-space, F = 4/3 E* sqrt(R) delta^1.5, at speed V [m/s].

    Returns (max overlap delta_max [m], max force F_max [N], contact duration [s]):
    delta_max = (15 m V² / (16 E* sqrt(R)))^(2/5), F_max = 4/3 E* sqrt(R) delta_max^1.5,
    duration = 2.9432 delta_max / V (Johnson, Contact Mechanics, eq. 11.24).
    """
    delta = (15.0 * mass * velocity**2 / (16.0 * e_star * math.sqrt(radius)))**0.4
    force = 4.0 / 3.0 * e_star * math.sqrt(radius) * delta**1.5
    return delta, force, 2.9432 * delta / velocity


def impact_volume(mass, velocity, hardness):
    """Eq. 10: indentation volume of a rigid sphere, elastic energy neglected,
    I_V = m V² / (2H) [m³]."""
    return mass * velocity**2 / (2.0 * hardness)


def cap_depth(volume, radius):
    """Depth h [m] of a spherical cap of the given volume on a sphere of radius R, shallow
    (h << R): V = pi R h²."""
    return math.sqrt(volume / (math.pi * radius))


def ideal_plastic_depth(force, radius, hardness):
    """Quasi-static ideal-plastic indentation depth h = F / (2 pi R H) [m] (shallow,
    elasticity and pile-up neglected); the contact diameter is 2 sqrt(2 R h)."""
    return force / (2.0 * math.pi * radius * hardness)
