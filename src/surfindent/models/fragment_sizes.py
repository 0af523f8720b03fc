"""Size distributions of fragments by mass, and their comparison with a binned distribution. Pure numpy. Fragments of
one material have masses in proportion to d³, so the distribution "by mass" weighs each diameter by d³. ``d_p`` is the
diameter below which p % of the mass lies: for a set of fragments, the smallest diameter whose cumulative mass share
reaches p % (a step function: breakage by equal splits makes few distinct sizes); for a binned distribution
(``data/sand_fragments_psd.csv``, mass uniform in diameter within a bin), the diameter where the piecewise-linear
cumulative curve reaches p %."""
from typing import Optional

import numpy as np

PERCENTILES = (10, 50, 90)


def fragment_diameters(radii: "np.typing.ArrayLike", fragment: "Optional[np.typing.ArrayLike]" = None) -> np.ndarray:
    """Volume-equivalent diameters [m] of fragments made of spheres of ``radii`` [m] (N,): sphere k belongs to fragment
    ``fragment[k]`` (labels 0..F-1; None: each sphere is a fragment, the split sphere's). One density: the volume is
    the spheres' summed volume."""
    r3 = np.asarray(radii, dtype=float) ** 3
    if fragment is None:
        return 2 * np.cbrt(r3)
    return 2 * np.cbrt(np.bincount(np.asarray(fragment, dtype=int), weights=r3))


def mass_passing(diameters: "np.typing.ArrayLike") -> tuple:
    """The cumulative mass distribution of fragments of ``diameters`` [m], > 0: ``(d, passing)``, the diameters sorted
    [m], and the share of the mass in fragments of that diameter or smaller [-] (the last is 1). ValueError for no
    fragments or a diameter that is not > 0."""
    d = np.sort(np.asarray(diameters, dtype=float).ravel())
    if len(d) == 0 or not np.all(d > 0):
        raise ValueError("mass_passing: need at least one fragment, every diameter > 0")
    mass = d**3
    return d, np.cumsum(mass) / mass.sum()


def mass_percentiles(diameters: "np.typing.ArrayLike", percentiles: "np.typing.ArrayLike" = PERCENTILES) -> np.ndarray:
    """d_p [m] of fragments of ``diameters`` [m] (module doc), one per p in ``percentiles``, p in (0, 100]."""
    d, passing = mass_passing(diameters)
    p = np.asarray(percentiles, dtype=float) / 100.0
    return d[np.minimum(np.searchsorted(passing, p * (1 - 1e-12)), len(d) - 1)]


def binned_passing(d_min: "np.typing.ArrayLike", d_max: "np.typing.ArrayLike",
                   mass_fraction: "np.typing.ArrayLike") -> tuple:
    """The cumulative mass curve of a binned distribution (bin edges d_min, d_max [m], contiguous, increasing; mass
    share per bin [-], summing to 1), at the bins' edges: ``(edges, passing)``, d_min[0], d_max[0], d_max[1], ... [m]
    and the mass share below each [-] (0 at the first edge, 1 at the last)."""
    edges = np.concatenate([[np.asarray(d_min, dtype=float)[0]], np.asarray(d_max, dtype=float)])
    return edges, np.concatenate([[0.0], np.cumsum(mass_fraction)])


def binned_percentiles(d_min: "np.typing.ArrayLike", d_max: "np.typing.ArrayLike", mass_fraction: "np.typing.ArrayLike",
                       percentiles: "np.typing.ArrayLike" = PERCENTILES) -> np.ndarray:
    """d_p [m] of a binned distribution (as :func:`binned_passing`; mass uniform in diameter within a bin), one per p in
    ``percentiles``, p in (0, 100]."""
    edges, passing = binned_passing(d_min, d_max, mass_fraction)
    return np.interp(np.asarray(percentiles, dtype=float) / 100.0, passing, edges)


def compare(diameters: "np.typing.ArrayLike", d_min: "np.typing.ArrayLike", d_max: "np.typing.ArrayLike",
            mass_fraction: "np.typing.ArrayLike", percentiles: tuple = PERCENTILES) -> dict:
    """Fragments of ``diameters`` [m] beside a binned distribution (:func:`binned_passing`), at the p in ``percentiles``
    (in (0, 100]): ``fragments`` (count), ``d`` and ``d_reference`` (d_p of each, [m], dicts by p), ``ratio`` (d_p / d_p
    reference, by p), ``mass_below`` and ``mass_above`` (the fragments' mass share below the distribution's smallest and
    above its largest diameter [-])."""
    d = np.asarray(diameters, dtype=float)
    ours = mass_percentiles(d, percentiles)
    ref = binned_percentiles(d_min, d_max, mass_fraction, percentiles)
    mass = d**3
    lo, hi = float(np.min(d_min)), float(np.max(d_max))
    return dict(fragments=int(len(d)), d=dict(zip(percentiles, ours.tolist())),
                d_reference=dict(zip(percentiles, ref.tolist())),
                ratio=dict(zip(percentiles, (ours / ref).tolist())),
                mass_below=float(mass[d < lo].sum() / mass.sum()), mass_above=float(mass[d > hi].sum() / mass.sum()))
