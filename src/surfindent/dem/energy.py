"""The energy books of a crushing: every term from its own mechanism, the residual what is left.

Work in is the plates' work alone (the plugin engine's ``plate_work``: the rigid motion of the
plates on their contact partners). It goes into

- ``plastic``: the plates' plastic work (:attr:`Surface.plastic_work`, load x plastic displacement);
- ``elastic``: the elastic energy stored now in every contact (the sand law's
  ``elasticEnergies``: sand-sand normal, shear, bonds and rolling moments, sand-steel and steel-steel
  Hertz-Mindlin normal and shear, sand-steel rolling moments);
- ``kinetic``: of the sand (YADE's ``utils.kineticEnergy``, dynamic bodies only);
- ``damping_numerical``: NewtonIntegrator's damping (``nonviscDamp``), ``damping_viscous``: the
  Hertz-Mindlin contacts' viscous damping (``normDampDissip`` + ``shearDampDissip``) and the damped
  sand contacts' (``sand_viscous``);
- ``rolling``: the rolling moments of the damped sand contacts (``sand_rolling``) and of the
  sand-steel contacts (``sand_steel_rolling``, the plugin's Law2_ScGeom_MindlinPhys_SandSteel), lost
  at their cap, as their stiffness changes and (sand-steel) when a contact ends; ``stiffness_fall``:
  the damped sand contacts' shear elastic energy lost as the shear stiffness changes at a held force
  (``sand_shear_stiffness``; the plain SandPhys keeps its force, and gives back more than it stored
  where the stiffness fell);
- ``friction``: sliding in sand contacts (``sand_friction``) and Hertz-Mindlin ones
  (``frictionDissipation``);
- ``breaks``: removed at the breaks (the parents' contacts' elastic energy less the new steel
  contacts', and the kinetic energy lost: the breaker's events);
- ``bond_breaks`` and ``contact_ends``: the elastic energy of a bond when it breaks, and the
  shear energy of a sand contact when it ends.

``residual`` = work in - all of these: 0 for books that close; < 0 where the model created
energy. ``release`` (the energy the shrinking rest overlaps put into the sand contacts) is such
a source, recorded on its own; where it is paid from what the breaks removed (the crushing's
``release_budget``), it is that energy put back, and ``breaks`` is the net removal. Signs: every
term > 0 as named (a dissipation, a store).

YADE traps met here: an OpenMPAccumulator attribute assigned from Python reads back garbage,
and ``O.energy.clear()`` ends the process with a double free. So nothing is reset: the
ledger keeps, for each cumulative term, its total at the last checkpoint (in the run's state,
saved with it) and the raw value when the scene was last built or read back.
"""
from typing import Optional

# cumulative terms in O.energy, by the names the plugin and NewtonIntegrator give them
TRACKED = {"plate_work": "plate_work", "nonviscDamp": "damping_numerical", "sand_friction": "sand_friction",
           "sand_release": "release", "sand_bond_break": "bond_breaks", "sand_contact_end": "contact_ends",
           "sand_viscous": "damping_viscous", "sand_rolling": "rolling", "sand_steel_rolling": "rolling",
           "sand_shear_stiffness": "stiffness_fall"}
MINDLIN = ("frictionDissipation", "normDampDissip", "shearDampDissip")     # the Hertz-Mindlin law's own sums
STEEL_LAWS = ("Law2_ScGeom_MindlinPhys_Mindlin", "Law2_ScGeom_MindlinPhys_SandSteel")  # the contacts with steel
TERMS = ("work_in", "plastic", "elastic", "kinetic", "damping_numerical", "damping_viscous", "friction", "breaks",
         "bond_breaks", "contact_ends", "rolling", "stiffness_fall", "release", "residual")


def laws() -> tuple:
    """The scene's sand law and Hertz-Mindlin law (the ``contacts`` InteractionLoop's).

    Returns
    -------
    tuple
        ``(Law2_ScGeom_SandPhys_Sand, Law2_ScGeom_MindlinPhys_Mindlin)``; the latter inside the sand-steel
        rolling law (``Law2_ScGeom_MindlinPhys_SandSteel.mindlin``) where the scene has one.
    """
    from yade import O
    loop = next(e for e in O.engines if getattr(e, "label", "") == "contacts")
    sand = next(f for f in loop.lawDispatcher.functors if type(f).__name__ == "Law2_ScGeom_SandPhys_Sand")
    steel = next(f for f in loop.lawDispatcher.functors if type(f).__name__ in STEEL_LAWS)
    return sand, getattr(steel, "mindlin", steel)


def _raw() -> dict:
    """The cumulative sums as YADE holds them now (since the scene was built or read back)."""
    from yade import O
    items = dict(O.energy.items())
    out = {name: float(items.get(name, 0.0)) for name in TRACKED}
    _, mindlin = laws()
    out.update({name: float(getattr(mindlin, name)) for name in MINDLIN})
    return out


class EnergyLedger:
    """The cumulative energy terms of a run across its checkpoints' reloads.

    Parameters
    ----------
    state : dict
        The run's state (saved in its checkpoints); the ledger keeps its totals under
        ``energy_offsets``.
    """

    def __init__(self, state: dict):
        self.state = state
        self.state.setdefault("energy_offsets", {})
        self.baseline: Optional[dict] = None

    def rebase(self) -> None:
        """The scene was built or read back: count YADE's sums from their values now."""
        self.baseline = _raw()

    def totals(self) -> dict:
        """Each cumulative term since the run began [J].

        Returns
        -------
        dict
        """
        raw, base, offsets = _raw(), self.baseline or {}, self.state["energy_offsets"]
        return {k: offsets.get(k, 0.0) + raw[k] - base.get(k, 0.0) for k in raw}

    def fold(self) -> None:
        """Before a checkpoint is written: the totals go into the state, counted again from here."""
        self.state["energy_offsets"] = self.totals()
        self.rebase()

    def balance(self, plastic: float, breaks: float, release_paid: bool = False) -> dict:
        """The books now [J]: :data:`TERMS` (module doc).

        Parameters
        ----------
        plastic : float
            Both plates' plastic work [J].
        breaks : float
            Energy removed at the breaks so far [J].
        release_paid : bool, optional
            The release was paid from the energy the breaks removed (the crushing's ``release_budget``): what it put
            back is a transfer, and ``breaks`` is what the breaks removed less the release.

        Returns
        -------
        dict
        """
        from yade import utils
        t = self.totals()
        sand, _ = laws()
        out = dict(work_in=t["plate_work"], plastic=plastic, elastic=float(sum(sand.elasticEnergies().values())),
                   kinetic=float(utils.kineticEnergy()), damping_numerical=t["nonviscDamp"],
                   damping_viscous=t["normDampDissip"] + t["shearDampDissip"] + t["sand_viscous"],
                   friction=t["sand_friction"] + t["frictionDissipation"], breaks=breaks,
                   bond_breaks=t["sand_bond_break"], contact_ends=t["sand_contact_end"],
                   rolling=t["sand_rolling"] + t["sand_steel_rolling"],
                   stiffness_fall=t["sand_shear_stiffness"], release=t["sand_release"])
        if release_paid:
            out["breaks"] = breaks - out["release"]
        sinks = ("plastic", "elastic", "kinetic", "damping_numerical", "damping_viscous", "friction", "breaks",
                 "bond_breaks", "contact_ends", "rolling", "stiffness_fall")
        out["residual"] = out["work_in"] - sum(out[k] for k in sinks)
        return out
