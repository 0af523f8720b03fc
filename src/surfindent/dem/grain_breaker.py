"""Grain breakage in the current YADE scene: who is overstressed, and the replacement.

The model is in :mod:`surfindent.models.breakage_law` (strength, limit, fragment pattern).
:meth:`GrainBreaker.check` takes every body's average stress from YADE's own C++
``bodyStressTensors`` (the Love-Weber stress, (1/V) sum of force x lever over its contacts,
V the sphere's volume) and breaks every breakable grain whose characteristic stress exceeds
its strength; :meth:`GrainBreaker.break_grain` replaces one grain by its two fragments
(the pattern of the parameters: equal halves or an uneven split).

What a replacement conserves (measured per event in :attr:`GrainBreaker.events`):

- volume: the two fragments' volumes add up to the parent's (to round-off), at the
  sand's density, so
- mass, exactly: the first fragment takes its volume fraction of the parent's mass, the
  second the remainder,
  their inertia that of a sphere of that mass;
- linear momentum, exactly: every fragment gets the parent's velocity;
- no energy is created: the parent's contacts and their elastic energy go with it; a
  fragment's contacts with sand (its sibling, the parent's neighbours) start at the overlap
  they are found at (the plugin's ``SandPhys.restOverlap``: no force, no energy); its contacts
  with steel start at its overlap with the steel sphere, which is at most the parent's (the
  fragment lies inside the parent), with a smaller radius: the event records this energy
  (``elastic_after``) beside the parent's (``elastic_before``); the fragments do not spin,
  so the kinetic energy drops by the parent's rotational energy.

YADE's own ``yade.bf`` was evaluated first (docs/model.md §7, docs/validation.md): its
``replaceSphere`` lays the fragments on a lattice that follows the predicate's box, not the
parent, failed in dense packings (0 of 14 replacements) and left the first fragments of a
diametral test touching neither plate; its checks are Python loops over bodies (97 % of the
wall time). The replacement here always succeeds, in the parent's own volume.
"""
import math

import numpy as np

from ..models.breakage_law import characteristic_stresses, split
from . import masks
from .contacts import contact_energy, sand_law_is_hertz


class GrainBreaker:
    """The breakable grains of a scene and their breakage history.

    Parameters
    ----------
    params : BreakageLaw
    material : yade.wrapper.Material
        Material of the fragments (the sand's SandMat).
    steel : yade.wrapper.Material
        Material of the steel the fragments touch (for the energy of their new contacts).
    rng : numpy.random.Generator
        For the strengths (seeded: reproducible).
    mask : int, optional
        Collision mask of the fragments.

    Attributes
    ----------
    strength : dict
        Body id -> strength sigma_f [Pa] of every grain and fragment (inf below the limit).
    events : list of dict
        One per breakage: iteration, time [s], id, radius [m], force [N] (largest contact
        force), stress [Pa], strength [Pa], direction (the split's axis), fragments (ids),
        volume_before, volume_after [m³], mass_before, mass_after [kg], momentum_before,
        momentum_after [kg m/s, 3 floats], kinetic_before, kinetic_after,
        elastic_before (the parent's contacts), elastic_after (the fragments' new steel
        contacts) [J].
    """

    def __init__(self, params, material, steel, rng, mask: int = masks.GRAIN):
        self.params = params
        self.material = material
        self.steel = steel
        self.rng = rng
        self.mask = mask
        self.strength = {}
        self.events = []

    @property
    def grain_ids(self) -> list:
        """The ids of the grains and fragments it looks after, sorted.

        Returns
        -------
        list of int
        """
        return sorted(self.strength)

    def removed_energy(self) -> float:
        """The energy the breaks so far removed from the scene [J]: the parents' contacts' elastic energy less the
        fragments' new steel contacts', and the kinetic energy lost (the events')."""
        return float(sum(e["elastic_before"] - e["elastic_after"] + e["kinetic_before"] - e["kinetic_after"]
                         for e in self.events))

    def register(self, ids, breakable: bool = True) -> None:
        """Draw the strengths of new grains.

        Parameters
        ----------
        ids : sequence of int
            Sphere bodies of the scene.
        breakable : bool, optional
            False: looked after (:attr:`grain_ids`) but never split (an infinite strength; no draw).
        """
        from yade import O
        for i in ids:
            self.strength[int(i)] = self.params.draw_strength(2.0 * O.bodies[i].shape.radius, self.rng) \
                if breakable else math.inf

    def overstressed(self) -> list:
        """The grains whose characteristic stress exceeds their strength now.

        Returns
        -------
        list of tuple
            ``(id, stress [Pa], direction)``, most overstressed (stress / strength) first;
            direction: the minor principal stress direction (unit, 3 floats).
        """
        from yade import O, _utils
        breakable = [b for b, s in self.strength.items() if s != math.inf]
        if not breakable:
            return []
        tensors = _utils.bodyStressTensors()
        sigma = np.array([[tuple(tensors[b].row(k)) for k in range(3)] for b in breakable])
        stress, minor = characteristic_stresses(sigma)
        strength = np.array([self.strength[b] for b in breakable])
        over = np.flatnonzero(stress > strength)
        out = [(breakable[k], float(stress[k]), minor[k]) for k in over if O.bodies[breakable[k]] is not None]
        out.sort(key=lambda t: -t[1] / self.strength[t[0]])
        return out

    def check(self) -> int:
        """Break every overstressed grain (one pass).

        Returns
        -------
        int
            The number of grains broken.
        """
        broken = self.overstressed()
        for b, sigma, direction in broken:
            self.break_grain(b, sigma, direction)
        return len(broken)

    def break_grain(self, gid: int, stress: float = math.nan, direction=(1.0, 0.0, 0.0)) -> list:
        """Replace a grain by its two fragments (module doc).

        Parameters
        ----------
        gid : int
            The grain.
        stress : float, optional
            Its characteristic stress [Pa] (for the record).
        direction : 3 floats, optional
            The split's axis (the minor principal stress direction).

        Returns
        -------
        list of int
            The fragments' ids.
        """
        from yade import O, Vector3, utils
        b = O.bodies[gid]
        st = b.state
        radius, centre, vel, mass = b.shape.radius, np.array(tuple(st.pos)), Vector3(st.vel), st.mass
        kinetic_before = 0.5 * mass * vel.squaredNorm() + 0.5 * st.inertia[0] * st.angVel.squaredNorm()
        hertz = sand_law_is_hertz()
        neighbours, largest, elastic_before = [], 0.0, 0.0
        for i in O.interactions.withBody(gid):
            if not i.isReal:
                continue
            neighbours.append(i.id2 if i.id1 == gid else i.id1)
            largest = max(largest, (i.phys.normalForce + i.phys.shearForce).norm())
            elastic_before += contact_energy(i, hertz)
        fraction = self.params.draw_fraction(self.rng)
        centres, radii = split(centre, radius, direction, fraction)
        masses = np.array([mass * fraction, mass - mass * fraction])
        strength = self.strength.pop(gid)
        O.bodies.erase(gid)
        new = []
        for c, r, m in zip(centres, radii, masses):
            f = utils.sphere(tuple(map(float, c)), float(r), material=self.material, mask=self.mask)
            f.state.mass = float(m)
            f.state.inertia = Vector3(1, 1, 1) * (0.4 * float(m) * float(r)**2)
            f.state.vel = vel
            new.append(f)
        ids = list(O.bodies.append(new))
        self.register(ids)
        after = [O.bodies[i].state for i in ids]
        self.events.append(dict(
            iteration=O.iter, time=O.time, id=gid, radius=radius, force=largest, stress=stress, strength=strength,
            direction=[float(c) for c in direction], fraction=fraction, fragments=ids,
            volume_before=4.0 / 3.0 * math.pi * radius**3, volume_after=float(np.sum(4.0 / 3.0 * math.pi * radii**3)),
            mass_before=mass, mass_after=float(sum(s.mass for s in after)),
            momentum_before=[mass * c for c in vel],
            momentum_after=[float(sum(s.mass * s.vel[k] for s in after)) for k in range(3)],
            kinetic_before=kinetic_before,
            kinetic_after=float(sum(0.5 * s.mass * s.vel.squaredNorm() for s in after)),
            elastic_before=elastic_before, elastic_after=self._steel_energy(centres, radii, neighbours)))
        return ids

    def _steel_energy(self, centres, radii, neighbours):
        """Hertz energy of the contacts the fragments will have with the parent's steel
        neighbours (the sand ones start at their rest overlap, without energy) [J]."""
        from yade import O
        sand = self.material
        e_sand, e_steel = sand.young / (1 - sand.poisson**2), self.steel.young / (1 - self.steel.poisson**2)
        e_star = 1.0 / (1.0 / e_sand + 1.0 / e_steel)
        energy = 0.0
        for q in neighbours:
            body = O.bodies[q]
            if body is None or body.material.label != self.steel.label:
                continue
            rq, xq = body.shape.radius, np.array(tuple(body.state.pos))
            for c, r in zip(centres, radii):
                overlap = r + rq - float(np.linalg.norm(c - xq))
                if overlap > 0:
                    energy += 0.4 * (4.0 / 3.0) * e_star * math.sqrt(r * rq / (r + rq)) * overlap**2.5
        return energy

    def state_dict(self) -> dict:
        """What a checkpoint must keep (JSON-able): strengths, events and the random state.

        Returns
        -------
        dict
        """
        return dict(strength={str(k): v for k, v in self.strength.items()}, events=self.events,
                    rng=self.rng.bit_generator.state)

    def load_state_dict(self, state: dict) -> None:
        """Restore what :meth:`state_dict` returned.

        Parameters
        ----------
        state : dict
        """
        self.strength = {int(k): v for k, v in state["strength"].items()}
        self.events = list(state["events"])
        self.rng.bit_generator.state = state["rng"]
