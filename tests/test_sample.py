"""Sand-sample generation (pure numpy parts): size distribution, mass, loose cloud, seeding."""
import math

import numpy as np
import pytest

from surfindent import sample


def test_psd_file_is_a_valid_distribution():
    lo, hi, frac = sample.read_psd()
    assert np.all(hi > lo) and np.all(lo[1:] >= hi[:-1] - 1e-12)
    assert frac.sum() == pytest.approx(1.0, abs=1e-9)


def test_full_preset_has_one_grain_mass_in_about_15000_spheres():
    rng = np.random.default_rng(1)
    preset = sample.PRESETS["full"]
    radii = sample.draw_radii(preset.mass, 2650.0, sample.read_psd(), rng)
    mass = np.sum(2650.0 * 4.0 / 3.0 * math.pi * radii**3)
    assert mass == pytest.approx(2650.0 * math.pi / 6.0 * 1.54e-3**3, rel=1e-12)
    assert 12_000 <= len(radii) <= 18_000
    small = sample.draw_radii(sample.PRESETS["small"].mass, 2650.0, sample.read_psd(), rng)
    assert len(small) <= 3000


def test_drawn_radii_follow_the_mass_fractions():
    lo, hi, frac = sample.read_psd()
    radii = sample.draw_radii(sample.PRESETS["full"].mass, 2650.0, (lo, hi, frac), np.random.default_rng(2))
    d = 2 * radii
    share = np.array([np.sum(d[(d >= a * 0.99) & (d < b * 0.99)]**3) for a, b in zip(lo, hi)]) / np.sum(d**3)
    # the common radius factor moves bin edges by < 1 %: compare per bin within 10 % of its share
    assert np.allclose(share, frac, rtol=0.1)


def test_loose_cloud_has_no_overlap_and_stays_in_the_box():
    rng = np.random.default_rng(3)
    radii = sample.draw_radii(sample.PRESETS["small"].mass, 2650.0, sample.read_psd(), rng)
    centres, height = sample.loose_cloud(radii, 1e-3, 0.33, rng)
    assert np.all(centres[:, :2] >= radii[:, None] - 1e-15) and np.all(centres[:, :2] <= 1e-3 - radii[:, None] + 1e-15)
    assert np.all(centres[:, 2] >= radii) and np.all(centres[:, 2] <= height - radii)
    from scipy.spatial import cKDTree
    pairs = cKDTree(centres).query_pairs(2 * radii.max(), output_type="ndarray")
    gap = np.linalg.norm(centres[pairs[:, 0]] - centres[pairs[:, 1]], axis=1) - radii[pairs].sum(axis=1)
    assert gap.min() >= 0


def test_same_seed_same_cloud_other_seed_other_cloud():
    def cloud(seed):
        rng = np.random.default_rng(seed)
        r = sample.draw_radii(sample.PRESETS["small"].mass, 2650.0, sample.read_psd(), rng)
        return r, sample.loose_cloud(r, 1e-3, 0.33, rng)[0]
    (r1, c1), (r2, c2), (r3, c3) = cloud(5), cloud(5), cloud(6)
    assert np.array_equal(r1, r2) and np.array_equal(c1, c2)
    assert not np.array_equal(c1, c3)


def test_bad_preparation_inputs_are_refused():
    with pytest.raises(ValueError, match="preset"):
        sample.PrepInputs(preset="huge")
    with pytest.raises(ValueError, match="sand"):
        sample.PrepInputs(sand="XX")
    with pytest.raises(ValueError, match="cloud_fraction"):
        sample.PrepInputs(cloud_fraction=0.6)


def test_inertial_number_speed():
    """v = I h sqrt(P/rho)/d, so that gamma_dot d sqrt(rho/P) = I with gamma_dot = v/h."""
    v = sample.plane_speed(1e-3, 3e-4, 1e6, 2650.0, 1e-4)
    assert (v / 3e-4) * 1e-4 * math.sqrt(2650.0 / 1e6) == pytest.approx(1e-3, rel=1e-12)


def test_tiled_sample_is_the_same_layer_on_a_larger_box(tmp_path):
    src = sample.load(sample.default_path("small"))
    tiled = sample.load(sample.tile(src.path, 2, str(tmp_path / "tiled.h5")))
    assert len(tiled.radii) == 4 * len(src.radii) and tiled.box == pytest.approx(2 * src.box)
    assert tiled.preload == pytest.approx(4 * src.preload) and tiled.plane_z == src.plane_z
    assert np.all(tiled.positions[:, :2] > 0) and np.all(tiled.positions[:, :2] < tiled.box)
    assert np.allclose(np.sort(tiled.positions[:, 2]), np.sort(np.tile(src.positions[:, 2], 4)))
