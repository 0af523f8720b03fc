"""The size distributions by mass (surfindent.models.fragment_sizes) against hand-made ones whose
percentiles are worked out by hand below; the crushing's PSD figure and numbers come from them."""
import numpy as np
import pytest

from surfindent.models import fragment_sizes

MM = 1e-3


def test_a_set_of_fragments_by_mass_worked_by_hand():
    """One 2 mm fragment and eight of 1 mm: each size holds half the mass (8 against 8 x 1 mm^3),
    so the mass passing is 1/16 ... 8/16 at 1 mm and 1 at 2 mm: d10 = d50 = 1 mm, d90 = 2 mm
    (d_p: the smallest diameter whose cumulative share reaches p %)."""
    d = [2 * MM] + [1 * MM] * 8
    sizes, passing = fragment_sizes.mass_passing(d)
    np.testing.assert_allclose(passing, np.r_[np.arange(1, 9) / 16, 1.0], rtol=1e-12)
    np.testing.assert_allclose(fragment_sizes.mass_percentiles(d), [1 * MM, 1 * MM, 2 * MM], rtol=1e-12)
    np.testing.assert_allclose(fragment_sizes.mass_percentiles(d, (50.01,)), [2 * MM], rtol=1e-12)


def test_a_binned_distribution_by_hand():
    """Bins 0-1 mm (20 % of the mass) and 1-3 mm (80 %), mass uniform in diameter within a bin:
    d10 = 0.5 mm, d50 = 1 + 2 x 0.3/0.8 = 1.75 mm, d90 = 1 + 2 x 0.7/0.8 = 2.75 mm."""
    got = fragment_sizes.binned_percentiles([0, 1 * MM], [1 * MM, 3 * MM], [0.2, 0.8])
    np.testing.assert_allclose(got, [0.5 * MM, 1.75 * MM, 2.75 * MM], rtol=1e-12)


def test_compare_gives_ratios_and_the_mass_outside_the_reference():
    """The fragments above against the bins above: ratios d_p / d_p reference, and the mass share
    of fragments outside the bins' 0-3 mm (none here; with a 4 mm fragment added, its 64 of
    80 mm^3)."""
    c = fragment_sizes.compare([2 * MM] + [1 * MM] * 8, [0, 1 * MM], [1 * MM, 3 * MM], [0.2, 0.8])
    assert c["fragments"] == 9
    assert c["ratio"][10] == pytest.approx(2.0) and c["ratio"][50] == pytest.approx(1 / 1.75)
    assert c["ratio"][90] == pytest.approx(2 / 2.75)
    assert c["mass_below"] == 0 and c["mass_above"] == 0
    c = fragment_sizes.compare([4 * MM, 2 * MM] + [1 * MM] * 8, [0, 1 * MM], [1 * MM, 3 * MM], [0.2, 0.8])
    assert c["mass_above"] == pytest.approx(64 / 80) and c["d"][90] == pytest.approx(4 * MM)


@pytest.mark.parametrize("bad", [[], [1e-3, 0.0], [-1e-3]])
def test_no_fragment_or_a_size_not_above_zero_is_refused(bad):
    with pytest.raises(ValueError, match="every diameter > 0"):
        fragment_sizes.mass_passing(bad)


def test_a_fragment_of_spheres_has_their_summed_volume():
    """Two unit spheres in one fragment and a third alone: diameters 2 * 2^(1/3) and 2; without labels each sphere is
    a fragment."""
    d = fragment_sizes.fragment_diameters([1.0, 1.0, 1.0], [0, 0, 1])
    np.testing.assert_allclose(d, [2 * 2 ** (1 / 3), 2.0], rtol=1e-15)
    np.testing.assert_array_equal(fragment_sizes.fragment_diameters([1.0, 0.5]), [2.0, 1.0])
