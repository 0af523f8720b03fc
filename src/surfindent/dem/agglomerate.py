"""A crushable grain as an agglomerate of bonded spheres (docs/model.md §5.5, "The grain's representation").

The bonded-agglomerate representation of crushable grains (Robertson 2000; McDowell & Harireche 2002; Cheng,
Nakata & Bolton 2003): the grain is a random dense pack of spheres whose summed volume is the grain's (mass and solid
volume kept; the envelope is larger, the pack's pores are the room the fragments need), every pair closer than a
set gap is bonded by the plugin's sand-law bond (:yref:`SandPhys`: it holds up to ``normalStrength`` in tension
and ``shearStrength`` in shear and then breaks for good), made forceless at its distance. A fragment is a cluster
of spheres joined by intact grain bonds: the grain breaks by its bonds, no sphere is replaced and nothing is
released.

The pack is YADE's :func:`yade.pack.randomDensePack` (a periodic compression), run in a child process on one
thread: measured here, the same seed gives another pack on two threads (the parallel force sums change the
compression), so a run's grain would depend on ``--threads``.

Units: SI (m, Pa, N).
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

PACK_FUZZ = 0.2             # the pack's radii spread: +-20 % about the mean (randomDensePack's rRelFuzz)
PACK_CELL_SPHERES = 400     # spheres of randomDensePack's periodic cell
PACK_FRACTION = 0.62        # the solid fraction a random dense pack reaches, sizing the envelope it fills


def bond_pairs(centres, radii, gap: float) -> np.ndarray:
    """The pairs of spheres whose centres are closer than ``gap`` times their radii's sum (the bonds).

    Parameters
    ----------
    centres : array of shape (n, 3)
        [m].
    radii : array of shape (n,)
        [m].
    gap : float
        [-], >= 1.

    Returns
    -------
    ndarray of shape (M, 2)
        Indices (a < b), sorted.
    """
    from scipy.spatial import cKDTree
    c, r = np.asarray(centres, dtype=float), np.asarray(radii, dtype=float)
    pairs = np.array(sorted(cKDTree(c).query_pairs(2 * r.max() * gap)), dtype=int).reshape(-1, 2)
    near = np.linalg.norm(c[pairs[:, 0]] - c[pairs[:, 1]], axis=1) < gap * (r[pairs[:, 0]] + r[pairs[:, 1]])
    return pairs[near]


def dense_pack(d0: float, dsub: float, seed: int, gap: float) -> tuple:
    """A random dense pack of bonded spheres whose volume is that of a sphere of diameter ``d0``, centred on the
    origin: the largest cluster of the pack joined by :func:`bond_pairs` (the pack's rattlers, spheres caged without a
    neighbour within the gap, would be loose fragments from the start: 4 of 660 in the 0.8 mm grain), scaled to the
    grain's volume (the bonds are the same at any scale).

    Parameters
    ----------
    d0 : float
        Diameter of the solid grain [m].
    dsub : float
        Mean diameter of the pack's spheres before scaling [m] (radii uniform within +-:data:`PACK_FUZZ`).
    seed : int
        Seed of the pack.
    gap : float
        Bonding distance over the radii's sum [-] (:func:`bond_pairs`).

    Returns
    -------
    centres : ndarray of shape (n, 3)
        [m], their mean at the origin.
    radii : ndarray of shape (n,)
        [m]; sum(radii³) = (d0/2)³.

    Raises
    ------
    RuntimeError
        If the child process fails (its last line of error).
    """
    with tempfile.TemporaryDirectory(prefix="surfindent-pack-") as tmp:
        out = os.path.join(tmp, "pack.npz")
        src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONPATH=os.pathsep.join(
            [src] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
        args = json.dumps(dict(d0=d0, dsub=dsub, seed=int(seed), gap=gap, out=out))
        done = subprocess.run([sys.executable, "-m", "surfindent.dem.agglomerate", args], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            last = (done.stderr.strip().splitlines() or ["no message"])[-1]
            raise RuntimeError(f"the agglomerate's pack failed: {last}")
        with np.load(out) as f:
            return f["centres"], f["radii"]


def _pack_here(d0: float, dsub: float, seed: int, gap: float) -> tuple:
    """:func:`dense_pack` in this process (on YADE's threads)."""
    from yade import pack
    from ..models import clusters
    sphere = pack.inSphere((0.0, 0.0, 0.0), d0 / 2 / PACK_FRACTION ** (1 / 3))
    sp = pack.randomDensePack(sphere, radius=dsub / 2, rRelFuzz=PACK_FUZZ, spheresInCell=PACK_CELL_SPHERES,
                              memoizeDb=None, returnSpherePack=True, seed=seed)
    c, r = np.array([tuple(s[0]) for s in sp]), np.array([s[1] for s in sp])
    grain = clusters.cluster_labels(len(r), bond_pairs(c, r, gap)) == 0
    c, r = c[grain], r[grain]
    scale = ((d0 / 2) ** 3 / np.sum(r ** 3)) ** (1 / 3)
    c, r = c * scale, r * scale
    return c - c.mean(axis=0), r


def envelope_radius(centres: np.ndarray, radii: np.ndarray) -> float:
    """Radius of the smallest sphere about the origin holding the pack [m]."""
    return float(np.max(np.linalg.norm(centres, axis=1) + radii))


class GrainBonds:
    """The grain bonds of agglomerates and which of them hold.

    A grain bond is a :yref:`SandPhys` bond made by :meth:`create`; it is intact while its contact is real,
    bonded, and carries the strength it was made with (a wet bond that forms on a later contact of the same
    pair has the wet strength instead, :yref:`SandMat.bondStrength`). :meth:`update` marks the broken ones for
    good; the run calls it at its records.

    Parameters
    ----------
    pairs : array of shape (M, 2)
        Body ids of the bonded spheres.
    strengths : array of shape (M,)
        Each bond's tensile (and shear) strength [N].
    intact : array of shape (M,) of bool, optional
        Default: all.
    """

    def __init__(self, pairs, strengths, intact=None):
        self.pairs = np.asarray(pairs, dtype=int).reshape(-1, 2)
        self.strengths = np.asarray(strengths, dtype=float)
        self.intact = np.ones(len(self.pairs), bool) if intact is None else np.asarray(intact, dtype=bool)

    @classmethod
    def create(cls, ids, centres, radii, sigma_b: float, gap: float) -> "GrainBonds":
        """Bond every pair of the agglomerate's spheres whose centres are closer than ``gap`` times their radii's sum.

        Needs the scene's engines (the bonds are made by YADE's :func:`yade.utils.createInteraction`, then set:
        bonded, strength ``sigma_b`` times the smaller radius squared in tension and in shear, rest overlap equal
        to the overlap, negative across a gap, so that the bond starts forceless).

        Parameters
        ----------
        ids : sequence of int
            The spheres' body ids, in the order of ``centres`` and ``radii``.
        centres : array of shape (n, 3)
            [m] (relative positions suffice).
        radii : array of shape (n,)
            [m].
        sigma_b : float
            Bond strength [Pa].
        gap : float
            Bonding distance over the radii's sum [-], >= 1.

        Returns
        -------
        GrainBonds
        """
        from yade import utils
        r = np.asarray(radii, dtype=float)
        pairs, strengths = [], []
        for a, b in bond_pairs(centres, r, gap):
            i = utils.createInteraction(int(ids[a]), int(ids[b]))
            strength = sigma_b * min(r[a], r[b]) ** 2
            i.phys.bonded, i.phys.normalStrength, i.phys.shearStrength = True, strength, strength
            i.phys.restOverlap = i.geom.penetrationDepth
            pairs.append((int(ids[a]), int(ids[b])))
            strengths.append(strength)
        return cls(pairs, strengths)

    def update(self) -> int:
        """Mark the bonds broken since the last call (one pass over the scene's interactions); the number intact
        now."""
        from yade import O
        held = [(min(i.id1, i.id2), max(i.id1, i.id2), i.phys.normalStrength) for i in O.interactions
                if i.isReal and getattr(i.phys, "bonded", False)]
        held = np.array(held, dtype=float).reshape(-1, 3)
        n = int(max(self.pairs.max(initial=0), held[:, :2].max(initial=0))) + 1
        strength_of = dict(zip((held[:, 0] * n + held[:, 1]).astype(np.int64).tolist(), held[:, 2].tolist()))
        keys = (self.pairs.min(axis=1).astype(np.int64) * n + self.pairs.max(axis=1)).tolist()
        now = np.array([strength_of.get(k, np.nan) for k in keys], dtype=float)
        self.intact &= now == self.strengths
        return int(self.intact.sum())

    def fragment_labels(self, ids) -> np.ndarray:
        """Which fragment each of ``ids`` belongs to: clusters joined by intact grain bonds, as of the last
        :meth:`update`.

        Parameters
        ----------
        ids : sequence of int
            Body ids of the spheres (the agglomerates').

        Returns
        -------
        ndarray of shape (len(ids),)
            Labels 0, 1, ... by decreasing size (:func:`surfindent.models.clusters.cluster_labels`).
        """
        from ..models import clusters
        index = {int(b): k for k, b in enumerate(ids)}
        kept = self.pairs[self.intact]
        links = [(index[a], index[b]) for a, b in kept if a in index and b in index]
        return clusters.cluster_labels(len(index), np.array(links, dtype=int).reshape(-1, 2))

    def state_dict(self) -> dict:
        """What a checkpoint keeps (JSON-able)."""
        return dict(pairs=self.pairs.tolist(), strengths=self.strengths.tolist(), intact=self.intact.tolist())

    @classmethod
    def from_state_dict(cls, state: dict) -> "GrainBonds":
        """The bonds of :meth:`state_dict`."""
        return cls(state["pairs"], state["strengths"], state["intact"])


if __name__ == "__main__":      # dense_pack's child process: one JSON argument (d0, dsub, seed, out)
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    from surfindent.dem.locate import ensure_importable
    ensure_importable()
    kw = json.loads(sys.argv[1])
    centres, radii = _pack_here(kw["d0"], kw["dsub"], kw["seed"], kw["gap"])
    np.savez(kw["out"], centres=centres, radii=radii)
