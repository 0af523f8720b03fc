"""The crushing's energy books (surfindent.dem.energy) against the energy balance: work in (the
plates' work) = plastic work + stored elastic and kinetic energy + dissipation + what the breaks
remove; the residual is the energy the model created. Each term comes from its own mechanism. A sphere grain of the
earlier model (EARLIER_MODEL: its release of the halves' rest overlaps is what the books measure here; the default
agglomerate's books: tests/test_agglomerate.py)."""
import math

import pytest

from surfindent.scenarios.crushing import Crushing, CrushingInputs
from surfindent.scenarios.crushing_scene import EARLIER_MODEL

pytestmark = pytest.mark.yade


SMALL_GRAIN = 0.3e-3            # [m] a grain that breaks into a few dozen fragments at the full preset's 0.1 mm limit
SMALL_GRAIN_PLATES = 1.2e-3     # [m] its plates' width


def _books(**given):
    run = Crushing(CrushingInputs(**dict(dict(EARLIER_MODEL, hold_steps=2000, unload=False), **given)))
    run.run()
    return run._books(), run.measures()


def test_a_grain_squeezed_between_rigid_grids_stores_the_plates_work():
    """An unbreakable dry grain pressed between rigid grids: the plates' work goes into the contacts' elastic
    energy (Hertz) and a little dissipation, within 1 % (before: NewtonIntegrator's damping sum counted the grid
    spheres' load times the plate speed, 0.28 J of 1.39 J, and the step diverged: 2,480 J dissipated)."""
    b, _ = _books(preset="small", plates="rigid", wet=False, sigma_ref=math.inf)
    assert b["work_in"] > 0.5 and b["plastic"] == 0 and b["release"] == 0
    assert b["elastic"] == pytest.approx(b["work_in"], rel=0.03)
    assert abs(b["residual"]) < 0.01 * b["work_in"], b


@pytest.mark.slow
def test_the_small_crushings_books_close_but_for_the_release():
    """The small preset (three breaks, indentable plates): every sink counted, the only energy created is the rest
    overlaps' release (before the step's fix the residual was -116 times the work in: 620 um indents from a
    numerical instability)."""
    b, m = _books(preset="small")
    assert b["plastic"] > 0.5 * b["work_in"]
    assert abs(b["residual"] + b["release"]) < 0.01 * b["work_in"], b
    assert abs(m.energy_residual_share) < 0.05 and m.energy_release_share > 0


@pytest.mark.slow
def test_the_release_creates_energy_where_grains_break_many_times():
    """A 0.3 mm grain with the full preset's 0.1 mm limit (32 fragments, seconds): the release of the halves' rest
    overlaps puts in about a seventh of the plates' work (13.5 %), the books' residual (release 0: they close, -1.5 %,
    and the halves interpenetrate). Measured on 2026-12-25: a 0.4 mm grain on 1.5 mm plates gives the same (16.9 % of
    the work released, 97 fragments) at ten times the cost (226 s against 35 s beside two runs): its release-free
    run closes the plates on a collapsing pile for a long time."""
    b, _ = _books(preset="full", grain_diameter=SMALL_GRAIN, plate_size=SMALL_GRAIN_PLATES)
    assert b["release"] > 0.1 * b["work_in"]
    assert abs(b["residual"] + b["release"]) < 0.02 * b["work_in"], b
    b0, m0 = _books(preset="full", grain_diameter=SMALL_GRAIN, plate_size=SMALL_GRAIN_PLATES, release_speed=0.0)
    assert abs(b0["residual"]) < 0.02 * b0["work_in"] and b0["release"] == 0
    assert m0.cluster_solid_fraction > 2       # but without the release the halves interpenetrate


@pytest.mark.slow
def test_a_release_paid_by_the_breaks_keeps_the_books():
    """The 0.3 mm grain again, the release paid from what the breaks removed (``release_budget="breaks"``): it puts
    back no more than they removed (up to one check period's overshoot) and the books close within 5 % of the work
    in (-0.9 %; unpaid, the test above: about -15 %)."""
    b, m = _books(preset="full", grain_diameter=SMALL_GRAIN, plate_size=SMALL_GRAIN_PLATES, release_budget="breaks")
    assert b["release"] > 0 and b["breaks"] > -0.02 * b["release"], b     # net removal, within the overshoot
    assert abs(b["residual"]) < 0.05 * b["work_in"], b
    assert abs(m.energy_residual_share) < 0.05
