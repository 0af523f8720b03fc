"""Closed-form references (SI units) the simulations are compared with."""
import math


def effective_modulus(young1: float, poisson1: float, young2: float, poisson2: float) -> float:
    """Effective modulus of two elastic bodies in contact (as YADE's Hertz-Mindlin law).

    Parameters
    ----------
    young1, young2 : float
        Young's moduli E1, E2 [Pa].
    poisson1, poisson2 : float
        Poisson's ratios nu1, nu2 [-].

    Returns
    -------
    float
        E* with 1/E* = (1 - nu1²)/E1 + (1 - nu2²)/E2 [Pa].
    """
    return 1.0 / ((1 - poisson1**2) / young1 + (1 - poisson2**2) / young2)


def hertz_impact(mass: float, radius: float, e_star: float, velocity: float) -> tuple:
    """Elastic normal impact of a sphere on a rigidly held half-space.

    F = 4/3 E* sqrt(R) delta^1.5 (Johnson, Contact Mechanics, eq. 11.24).

    Parameters
    ----------
    mass : float
        Sphere mass m [kg].
    radius : float
        Sphere radius R [m].
    e_star : float
        Effective modulus E* [Pa] (:func:`effective_modulus`).
    velocity : float
        Impact speed V [m/s].

    Returns
    -------
    tuple of 3 floats
        Maximal overlap delta_max = (15 m V² / (16 E* sqrt(R)))^(2/5) [m], maximal force
        4/3 E* sqrt(R) delta_max^1.5 [N], contact duration 2.9432 delta_max / V [s].
    """
    delta = (15.0 * mass * velocity**2 / (16.0 * e_star * math.sqrt(radius)))**0.4
    force = 4.0 / 3.0 * e_star * math.sqrt(radius) * delta**1.5
    return delta, force, 2.9432 * delta / velocity


def impact_volume(mass: float, velocity: float, hardness: float) -> float:
    """Eq. 10: indentation volume of a rigid sphere, elastic energy neglected.

    Parameters
    ----------
    mass : float
        Indenter mass m [kg].
    velocity : float
        Impact speed V [m/s].
    hardness : float
        Hardness H [Pa].

    Returns
    -------
    float
        I_V = m V² / (2H) [m³].
    """
    return mass * velocity**2 / (2.0 * hardness)


def cap_depth(volume: float, radius: float) -> float:
    """Depth of a shallow spherical cap of a given volume (h << R: V = pi R h²).

    Parameters
    ----------
    volume : float
        Cap volume [m³].
    radius : float
        Sphere radius R [m].

    Returns
    -------
    float
        Depth h [m].
    """
    return math.sqrt(volume / (math.pi * radius))


def ideal_plastic_depth(force: float, radius: float, hardness: float) -> float:
    """Quasi-static ideal-plastic indentation depth of a sphere (shallow).

    Elasticity and pile-up neglected; the contact diameter is 2 sqrt(2 R h).

    Parameters
    ----------
    force : float
        Normal load F [N].
    radius : float
        Indenter radius R [m].
    hardness : float
        Hardness H [Pa].

    Returns
    -------
    float
        h = F / (2 pi R H) [m].
    """
    return force / (2.0 * math.pi * radius * hardness)


def scratch_width(force: float, hardness: float) -> float:
    """Groove width of an ideal-plastic sphere sliding under a normal load (shallow).

    The load is carried by the front half of the contact circle at the hardness:
    F = H pi w² / 8, so w = sqrt(8 F / (pi H)) (elasticity and pile-up neglected; the
    scratch hardness 8 F / (pi w²) of ASTM G171 is then H).

    Parameters
    ----------
    force : float
        Normal load F [N].
    hardness : float
        H [Pa].

    Returns
    -------
    float
        w [m].
    """
    return math.sqrt(8.0 * force / (math.pi * hardness))


def friction_limited_hardness(hardness: float, lateral_coefficient: float, friction: float) -> float:
    """The hardness a sliding contact meets under the original rule: H min(1, mu_a / mu).

    With a tangential force F_t = mu F_n a sphere flows laterally once F_t > a_i mu_a H, that
    is once F_n > (mu_a / mu) a_i H: below H when mu_a < mu.

    Parameters
    ----------
    hardness : float
        H [Pa].
    lateral_coefficient : float
        mu_a [-] (inf: no lateral flow, H itself).
    friction : float
        mu of the sliding contact [-].

    Returns
    -------
    float
        [Pa].
    """
    return hardness * min(1.0, lateral_coefficient / friction)


def scratch_depth(force: float, radius: float, hardness: float) -> float:
    """Groove depth under an ideal-plastic sliding sphere: the cap of chord w, h = w² / (8 R)
    (twice the static depth :func:`ideal_plastic_depth` at the same load).

    Parameters
    ----------
    force : float
        Normal load F [N].
    radius : float
        Sphere radius R [m].
    hardness : float
        H [Pa].

    Returns
    -------
    float
        h [m].
    """
    return scratch_width(force, hardness) ** 2 / (8.0 * radius)
