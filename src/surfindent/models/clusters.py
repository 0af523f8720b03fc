"""Clusters of fragments: connected groups, their extent in the plate plane and their height. Pure numpy/scipy. Two
fragments are connected when they touch (a real contact, bonded or not); a cluster is a connected component."""
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import ConvexHull, QhullError


def cluster_labels(n: int, pairs: "np.typing.ArrayLike") -> np.ndarray:
    """The cluster label of each of the ``n`` fragments (indices 0..n-1), shape (n,), from the index ``pairs`` (M, 2) of
    touching fragments: 0 for the largest cluster (by mass-free count), then by decreasing size."""
    pairs = np.asarray(pairs, dtype=int).reshape(-1, 2)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    order = np.argsort(-np.bincount(labels), kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return rank[labels]


def mass_shares(labels: "np.typing.ArrayLike", masses: "np.typing.ArrayLike") -> np.ndarray:
    """The mass share [-] of each cluster, heaviest first: the sums of ``masses`` (N,) [kg] over the spheres of each
    label of ``labels`` (N,) (:func:`cluster_labels`) over the sum of all; empty for no spheres."""
    labels, masses = np.asarray(labels, dtype=int), np.asarray(masses, dtype=float)
    if len(masses) == 0:
        return np.zeros(0)
    sums = np.bincount(labels, weights=masses)
    return np.sort(sums[sums > 0])[::-1] / masses.sum()


def in_plane_length(positions: "np.typing.ArrayLike", radii: "np.typing.ArrayLike") -> float:
    """Largest extent [m] in the x-y plane of spheres at ``positions`` (N, 3) [m] with ``radii`` (N,) [m]: the largest
    distance between two sphere centres projected on x-y, plus both radii (of the spheres of the convex hull of the
    centres); the diameter of a single sphere."""
    xy, r = np.asarray(positions, dtype=float)[:, :2], np.asarray(radii, dtype=float)
    if len(r) == 1:
        return float(2 * r[0])
    try:
        keep = ConvexHull(xy).vertices
    except (QhullError, ValueError):           # collinear or too few points
        keep = np.arange(len(r))
    p, q = xy[keep], r[keep]
    d = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2) + q[:, None] + q[None, :]
    return float(d.max())


def height(positions: "np.typing.ArrayLike", radii: "np.typing.ArrayLike") -> float:
    """Extent along z of spheres at ``positions`` (N, 3) [m] with ``radii`` (N,) [m]: max(z + r) - min(z - r) [m]."""
    z, r = np.asarray(positions, dtype=float)[:, 2], np.asarray(radii, dtype=float)
    return float(np.max(z + r) - np.min(z - r))


def near_footprint(points: "np.typing.ArrayLike", centres: "np.typing.ArrayLike", radii: "np.typing.ArrayLike",
                   margin: float) -> np.ndarray:
    """Which ``points`` (P, 2) of a plane (e.g. the grid spheres' x, y [m]) lie within ``margin`` [m] (>= 0) of a
    cluster's footprint, its sphere ``centres`` (N, 2) in the plane [m] and ``radii`` (N,) [m]: True where some sphere's
    disc (radius + margin) covers the point, shape (P,)."""
    from scipy.spatial import cKDTree
    points, centres = np.asarray(points, dtype=float).reshape(-1, 2), np.asarray(centres, dtype=float).reshape(-1, 2)
    radii = np.asarray(radii, dtype=float)
    if len(centres) == 0:
        return np.zeros(len(points), dtype=bool)
    reach = float(radii.max()) + margin
    near = np.zeros(len(points), dtype=bool)
    tree = cKDTree(centres)
    for k, candidates in enumerate(tree.query_ball_point(points, reach)):
        if candidates:
            d = np.linalg.norm(centres[candidates] - points[k], axis=1)
            near[k] = bool(np.any(d <= radii[candidates] + margin))
    return near


def mass_radius(positions: "np.typing.ArrayLike", radii: "np.typing.ArrayLike", fraction: float = 0.9) -> float:
    """The spread of spheres about the z axis: the radius [m] of the cylinder about x = y = 0 that holds ``fraction``
    of their mass (volume, one density), counting each sphere at its centre's distance from the axis."""
    xy, r = np.asarray(positions, dtype=float)[:, :2], np.asarray(radii, dtype=float)
    if len(r) == 0:
        return float("nan")
    dist = np.hypot(xy[:, 0], xy[:, 1])
    order = np.argsort(dist)
    cumulative = np.cumsum(r[order] ** 3) / np.sum(r ** 3)
    return float(dist[order][min(int(np.searchsorted(cumulative, fraction)), len(r) - 1)])


def solid_fraction(positions: "np.typing.ArrayLike", radii: "np.typing.ArrayLike", voxel: float) -> float:
    """The spheres' volume over the volume their cluster occupies [-]: the union of the spheres on a grid of cubic
    voxels of side ``voxel`` [m], closed morphologically with a ball of the spheres' median radius (the pores that a
    sphere of that size cannot enter count as occupied). About 0.52 for a simple cubic lattice of touching spheres,
    0.6-0.65 for a dense random packing; above 1 where spheres interpenetrate (their volume counted twice)."""
    from scipy import ndimage
    p, r = np.asarray(positions, dtype=float).reshape(-1, 3), np.asarray(radii, dtype=float)
    ball = max(1, int(round(float(np.median(r)) / voxel)))
    pad = ball + 1
    lo = (p - r[:, None]).min(axis=0) - pad * voxel
    shape = np.ceil(((p + r[:, None]).max(axis=0) + pad * voxel - lo) / voxel).astype(int) + 1
    occupied = np.zeros(shape, dtype=bool)
    for c, rad in zip(p, r):
        i0 = np.maximum(np.floor((c - rad - lo) / voxel).astype(int), 0)
        i1 = np.minimum(np.ceil((c + rad - lo) / voxel).astype(int) + 1, shape)
        axes = [lo[k] + voxel * np.arange(i0[k], i1[k]) for k in range(3)]
        gx, gy, gz = np.meshgrid(*axes, indexing="ij")
        inside = (gx - c[0]) ** 2 + (gy - c[1]) ** 2 + (gz - c[2]) ** 2 <= rad ** 2
        occupied[i0[0]:i1[0], i0[1]:i1[1], i0[2]:i1[2]] |= inside
    k = np.arange(-ball, ball + 1)
    structure = (k[:, None, None] ** 2 + k[None, :, None] ** 2 + k[None, None, :] ** 2) <= ball ** 2
    closed = ndimage.binary_closing(occupied, structure=structure)
    return float(np.sum(4.0 / 3.0 * np.pi * r ** 3) / (np.count_nonzero(closed) * voxel ** 3))
