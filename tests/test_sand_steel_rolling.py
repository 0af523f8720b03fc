"""The sand-steel contacts' rolling resistance (the plugin's Law2_ScGeom_MindlinPhys_SandSteel; the crushing's
``--rolling-contacts all``) against theory: the moment's stiffness, its cap at eta R F_n with R the sand sphere's
radius (not the two radii's mean), the work it books at the cap and when the contact ends, and the moment as
YADE's Python sees it (the plugin reads MindlinPhys through headers of another YADE version).

A GB sand sphere of 50 um (dynamic, every degree of freedom but the twist about the
normal blocked, so moved only by hand) is pressed onto a
steel sphere of the plates' 0.15 mm (not dynamic), as a fragment on a plate.
"""
import pytest

from surfindent.models.materials import GB_SAND, STEEL

pytestmark = pytest.mark.yade
R_SAND, R_STEEL = 50e-6, 150e-6       # [m]
PRESS = 1e-7                          # overlap [m]


def scene(eta=0.1):
    """The steel sphere at the origin, the sand sphere above it pressed by PRESS, engines of ``sand_engines`` with
    sand-steel rolling resistance ``eta``; one step made. Returns (sand id, steel id)."""
    from yade import O, utils
    from surfindent.dem.bodies import frict_mat, sand_mat
    from surfindent.dem.engines import sand_engines
    sand, steel = sand_mat(GB_SAND, 0.0), frict_mat(STEEL)
    O.materials.append(sand)
    O.materials.append(steel)
    s = O.bodies.append(utils.sphere((0, 0, 0), R_STEEL, material=steel, fixed=True))
    g = O.bodies.append(utils.sphere((0, 0, R_STEEL + R_SAND - PRESS), R_SAND, material=sand))
    O.bodies[g].state.blockedDOFs = "xyzXY"      # all but the twist, which no force turns (YADE: all blocked is static)
    O.engines = sand_engines(sand_contacts="damped", rolling_resistance=eta, steel_rolling=True)
    O.trackEnergy = True
    O.dt = 1e-9
    O.step()
    return g, s


def books():
    """O.energy's terms and the elastic energy stored now [J]."""
    from yade import O
    from surfindent.dem.energy import laws
    out = dict(O.energy.items())
    out.update(laws()[0].elasticEnergies())
    return out


def test_the_moment_grows_at_its_stiffness_up_to_eta_times_the_fragments_radius_times_fn_and_books_its_work():
    """Spun at w about x: the moment grows by k_r = 2.25 k_n (eta R)² per radian (R the sand sphere's radius, Ai et al.
    2011 type C) up to eta R F_n (F_n = kno u^1.5), against the spin; capped, ``sand_steel_rolling`` grows by the cap
    times the rotation, to round-off; the plugin's stored moment energy equals |M|²/(2 k_r) from YADE's Python view of
    momentBend and kr; when the contact ends, the moment's elastic energy is booked as lost."""
    from yade import O
    eta = 0.1
    g, s = scene(eta)
    i = O.interactions[s, g]
    fn, kn = i.phys.kno * PRESS ** 1.5, i.phys.kn
    assert kn == pytest.approx(1.5 * i.phys.kno * PRESS ** 0.5, rel=1e-9)
    kr, cap = 2.25 * kn * (eta * R_SAND) ** 2, eta * R_SAND * fn
    w = 1e3                                                                  # spin [rad/s]
    O.bodies[g].state.angVel = (w, 0, 0)
    O.step()
    rel = 1 if i.id1 == s else -1                                            # sign of (body 2 - body 1)'s spin
    assert i.phys.momentBend[0] == pytest.approx(-rel * kr * w * O.dt, rel=1e-6)
    assert i.phys.kr == pytest.approx(kr, rel=1e-9)
    steps = int(2 * cap / (kr * w * O.dt))                                   # twice the steps to the cap
    O.run(steps, True)
    assert i.phys.momentBend.norm() == pytest.approx(cap, rel=1e-9)
    e = books()
    assert e["sand_steel_rolling_moment"] == pytest.approx(i.phys.momentBend.norm() ** 2 / (2 * i.phys.kr), rel=1e-9)
    assert O.forces.t(g)[0] * w < 0                                          # against the spin
    before = e["sand_steel_rolling"]
    O.run(100, True)
    after = books()
    assert after["sand_steel_rolling"] - before == pytest.approx(cap * w * 100 * O.dt, rel=1e-6)
    stored = after["sand_steel_rolling_moment"]
    O.bodies[g].state.angVel = (0, 0, 0)
    O.bodies[g].state.pos = O.bodies[g].state.pos + (0, 0, 2 * PRESS)       # lifted off: the contact ends
    O.step()
    assert not O.interactions.has(s, g) or not O.interactions[s, g].isReal
    assert books()["sand_steel_rolling"] - after["sand_steel_rolling"] == pytest.approx(stored, rel=1e-6)


def test_free_rolling_and_steel_steel_contacts_carry_no_moment():
    """eta = 0: no moment on a spun sand sphere (the law adds none to Hertz-Mindlin's forces); two steel spheres
    (neither dynamic) pressed together carry none either, whatever eta."""
    from yade import O, utils
    g, s = scene(0.0)
    O.bodies[g].state.angVel = (1e3, 0, 0)
    O.run(50, True)
    assert O.interactions[s, g].phys.momentBend.norm() == 0
    assert books().get("sand_steel_rolling", 0.0) == 0
    O.reset()
    g, s = scene(0.1)
    t = O.bodies.append(utils.sphere((2 * R_STEEL - PRESS, 0, 0), R_STEEL, material=O.materials[1], fixed=True))
    O.bodies[t].state.angVel = (1e3, 0, 0)
    O.run(50, True)
    assert O.interactions[s, t].isReal and O.interactions[s, t].phys.momentBend.norm() == 0
