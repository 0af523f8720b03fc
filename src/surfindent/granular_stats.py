"""Statistics of the granular-surface contacts: contacts per surface sphere and normal angles.

A granular-surface contact is a real interaction between a surface body (grid sphere or
floor wall) and a grain. The angle of its normal is measured from the horizontal plane:
90 deg = vertical (along z), 0 deg = horizontal, always in [0, 90].
"""
import math

import numpy as np

MAX_CONTACTS = 100                       # last bin of the contacts-per-sphere histogram: >= 100
ANGLE_EDGES = np.linspace(0.0, 90.0, 19)  # 5 deg bins


def surface_contacts(surface_ids, grain_ids):
    """(per-sphere contact counts (len(surface_ids),), normal angles [deg] of every contact)."""
    from yade import O
    grains = set(grain_ids)
    counts = np.zeros(len(surface_ids), dtype=int)
    angles = []
    for k, sid in enumerate(surface_ids):
        for i in O.interactions.withBody(sid):
            if not i.isReal:
                continue
            other = i.id2 if i.id1 == sid else i.id1
            if other in grains:
                counts[k] += 1
                angles.append(math.degrees(math.asin(min(1.0, abs(i.geom.normal[2])))))
    return counts, np.array(angles)


def contacts_histogram(counts, inside=None):
    """Number of surface spheres with k = 0, 1, ..., MAX_CONTACTS (and more) grain contacts.

    ``inside``: boolean mask of the spheres that count for k = 0 (those under the sample);
    spheres with contacts always count. Sum over k of k * n_k = number of contacts (exact
    unless a sphere has more than MAX_CONTACTS contacts)."""
    counts = np.asarray(counts, dtype=int)
    keep = counts > 0 if inside is None else (counts > 0) | np.asarray(inside, dtype=bool)
    return np.bincount(np.minimum(counts[keep], MAX_CONTACTS), minlength=MAX_CONTACTS + 1)


def angle_histogram(angles):
    """Counts of contact normal angles [deg] in the 5-degree bins of ANGLE_EDGES (90 included)."""
    return np.histogram(np.asarray(angles, dtype=float), bins=ANGLE_EDGES)[0]


def histogram_peak(hist, skip_zero=True):
    """k with the most spheres (ignoring k = 0 when skip_zero)."""
    hist = np.asarray(hist)
    start = 1 if skip_zero else 0
    return int(start + np.argmax(hist[start:]))


def histogram_mean(hist):
    """Mean contacts per surface sphere over the spheres with at least one (0 if none).

    Steadier than the peak when few spheres are touched: with one to a few spheres per
    bin, the tallest bin can lie far from the bulk of the histogram."""
    hist = np.asarray(hist)
    touched = hist[1:].sum()
    return float(np.dot(np.arange(1, len(hist)), hist[1:]) / touched) if touched else 0.0
