"""The units of the command line and their conversion to SI: the one place it happens. The package computes in SI (m,
Pa, m/s, N, s). People type millimetres, gigapascals and metres per second. A physical input is a :class:`Quantity`: its
option name, the unit it is typed in, the factor to SI, its help text and the range it is accepted in. Each scenario's
inputs declare their quantities in their fields (:mod:`surfindent.models.inputs`); the command line converts typed
values with :meth:`Quantity.check`, sweeps turn SI values back into arguments with :meth:`Quantity.argument`, so no
other module multiplies by 1e-3 or 1e9 for an input. Conversion is ``typed value * factor`` (e.g. ``0.15 * 1e-3`` m),
the same expression the scenario defaults use, so a value given on the command line and the same value given as a
default are the same float."""
from dataclasses import dataclass

from ..errors import UserError

MPA = 1e6        # pascals per megapascal
MM = 1e-3        # metres per millimetre
UM = 1e-6        # metres per micrometre
GPA = 1e9        # pascals per gigapascal

# typed unit -> (SI units per typed unit, the SI unit)
TYPED_UNITS = {"-": (1.0, "-"), "m": (1.0, "m"), "mm": (MM, "m"), "um": (UM, "m"), "Pa": (1.0, "Pa"),
               "MPa": (MPA, "Pa"), "GPa": (GPA, "Pa"), "m/s": (1.0, "m/s"), "N": (1.0, "N"), "s": (1.0, "s"),
               "deg": (1.0, "deg"), "kg/m^3": (1.0, "kg/m^3")}


def unit_factor(unit: str) -> float:
    """SI units per typed unit: ``1e-3`` for ``"mm"``."""
    return TYPED_UNITS[unit][0]


def si_unit(unit: str) -> str:
    """The SI unit of a typed unit: ``"m"`` for ``"mm"``."""
    return TYPED_UNITS[unit][1]


@dataclass(frozen=True)
class Quantity:
    """A physical command-line option: ``name`` without the dashes (``"rs"`` for ``--rs``); the ``unit`` it is typed in
    (``"mm"``); ``factor``, SI units per typed unit (``1e-3`` for mm to m); ``help``, what the option means (the unit
    and the default are added by the command line); ``low``, ``high``, the plausible range of the typed value
    [:attr:`unit`], ends included: a value outside is a typing or unit mistake (a hardness of 1.7e9 GPa is Pa typed
    where GPa is asked), refused by :meth:`check` before any work starts; ``hint``, what a value outside the range most
    likely is, for the message; ``low_open``: ``low`` itself is refused, where the hint names it as the likely mistake
    (R_p typed in m, 0.01 for 10 mm)."""
    name: str
    unit: str
    factor: float
    help: str
    low: float = 0.0
    high: float = float("inf")
    hint: str = ""
    low_open: bool = False

    def range_text(self) -> str:
        """The plausible range as the messages and ``--help`` give it, e.g. ``"0.005 to 5 mm"``,
        ``"above 0.01 up to 1000 mm"``."""
        unit = f" {self.unit}" if self.unit != "-" else ""
        return (f"above {self.low:g} up to {self.high:g}{unit}" if self.low_open else
                f"{self.low:g} to {self.high:g}{unit}")

    def to_si(self, text: str) -> float:
        """The typed value (str or float, in :attr:`unit`) in SI units: ``float(text) * factor``."""
        return float(text) * self.factor

    def check(self, text: str) -> float:
        """The typed value (str or float, in :attr:`unit`) in SI units, as :meth:`to_si`; UserError if it is not a
        number or lies outside the plausible range (the message names the unit and the range)."""
        try:
            typed = float(text)
        except (TypeError, ValueError):
            raise UserError(f"{text!r} is not a number") from None
        above_low = self.low < typed if self.low_open else self.low <= typed
        if not (above_low and typed <= self.high):
            unit = f" {self.unit}" if self.unit != "-" else ""
            hint = f"; {self.hint}" if self.hint else ""
            raise UserError(f"{text}{unit} is outside the plausible range {self.range_text()}{hint}")
        return self.to_si(text)

    def from_si(self, value: float) -> float:
        """A SI value in the typed unit: ``value / factor`` [:attr:`unit`]."""
        return value / self.factor

    def argument(self, value: float) -> list:
        """Command-line arguments that give this SI value, e.g. ``["--rs", "0.15"]``: the option and the shortest
        decimal (in :attr:`unit`) whose :meth:`to_si` is ``value`` exactly, so a run started with it gets the very SI
        value a sweep holds."""
        typed = self.from_si(value)
        text = repr(typed)
        for digits in range(1, 18):
            candidate = f"{typed:.{digits}g}"
            if self.to_si(candidate) == value:
                text = candidate
                break
        return [f"--{self.name}", text]


# the physical options that are no input of a scenario (those are declared in their Inputs
# dataclasses: surfindent.models.inputs)
QUANTITIES = {q.name: q for q in (
    Quantity("min-load", "N", 1.0, "fit the indents at loads >= this", 0.0, 1e6, "loads are typed in N"),
    Quantity("hardness-true", "GPa", GPA, "hardness H the synthetic data are made with", 0.01, 100.0,
             "H is typed in GPa (2.3, not 2.3e9)"),
)}


def quantity(name: str) -> Quantity:
    """The :class:`Quantity` of an option, by its name without dashes (a key of :data:`QUANTITIES`)."""
    return QUANTITIES[name]


# SI unit of every quantity stored in the project's files (datasets by their name, inputs
# by their key), for the ``units`` attributes: "-" a dimensionless number or count, "steps"
# a number of time steps. Text and flags have no unit ("-"). Explicit units given to the
# writer take precedence; a numeric name missing here is written as "unknown" (a test
# fails on it).
FILE_UNITS = {
    # lengths [m]
    **dict.fromkeys((
        "rs", "radius", "radii", "indenter_radius", "ball_radius", "d_limit", "d_ref", "diameter", "diameter_threshold",
        "footprint_radius", "grid_size", "hertz_delta_max", "loading_path", "plate", "plate_size", "plate_side",
        "sample_box", "d10", "d50", "d90",
        "sample_plane_z", "x", "y", "depth", "positions", "position", "displacement", "path", "gap", "depth_bottom",
        "depth_top", "ball_displacement", "box", "plane_z", "d_min", "d_max", "z", "d43", "cluster_length",
        "crater_length", "crater_width", "crater_depth", "length", "grid_x", "grid_y", "grid_depth",
        "static_grid_depth", "subsphere_diameter",
        "groove_width", "groove_depth", "width_estimate", "static_depth", "static_depth_estimate", "station", "width",
        "centre", "slip", "slip_distance", "depth_before"), "m"),
    **dict.fromkeys(("hardness", "pressure", "cohesion", "sigma_ref", "strength", "stress", "scratch_hardness",
                     "grain_bond_strength"),
                    "Pa"),
    **dict.fromkeys(("velocity", "approach_speed", "speed", "plane_speed", "velocity_x", "rebound_speed",
                     "release_speed", "slip_speed"), "m/s"),
    **dict.fromkeys(("force", "floor_force", "load", "loads", "load_top", "load_bottom", "hertz_force_max",
                     "target_force", "sample_preload", "preload", "plane_force", "force_x", "force_z",
                     "tangential_force", "normal_load", "tangential_load", "normal_sand_steel", "normal_steel_steel",
                     "tangential_sand_steel", "tangential_steel_steel", "normal_load_mean"), "N"),
    **dict.fromkeys(("indentation_volume", "theory_volume", "iv_bottom", "iv_top", "volume", "volume_before",
                     "volume_after", "iv_bottom_region", "iv_top_region"), "m^3"),
    **dict.fromkeys(("yield_area", "area_per_sphere", "loaded_area"), "m^2"),
    **dict.fromkeys(("time", "dt", "wall_time_s", "wall_s", "contact_period"), "s"),
    **dict.fromkeys(("mass", "mass_before", "mass_after"), "kg"), "density": "kg/m^3",
    **dict.fromkeys(("plastic_work", "kinetic_energy_jump", "kinetic_before", "kinetic_after", "elastic_before",
                     "elastic_after"), "J"),
    **dict.fromkeys(("check_every", "control_every", "record_every", "stats_every", "hold_steps", "max_steps",
                     "checkpoint_every", "iteration", "steps"), "steps"),
    **dict.fromkeys((
        "ov", "damping", "dt_safety", "inertial", "inertial_number", "inertial_number_max", "load_factor",
        "density_scaling", "overshoot",
        "speed_factor", "weibull_m", "snapshots", "n_grains", "seed", "sample_seed", "n_fragments", "n_breaks", "ratio",
        "mass_fraction", "solid_fraction", "inside", "contacts_hist", "angle_hist", "projected_hist",
        "n_contacts", "fraction", "cluster", "fragment", "overlap_grain_grain_max", "overlap_grain_grain_p80",
        "overlap_grain_surface_max", "overlap_grain_surface_p80", "cloud_fraction", "compaction_inertial",
        "gravity_factor", "hold_speed_factor", "hold_tolerance", "reduced_friction", "settle_tolerance",
        "lateral_coefficient", "width_ratio", "depth_ratio", "friction_coefficient", "asymmetry", "phase",
        "settle_periods", "n_spheres", "solid_volume_ratio", "plate_contact_load_share", "overlap_ratio_p80",
        "overlap_ratio_max", "split_min_fraction", "min_fraction", "traction", "traction_peak", "traction_steady",
        "mu_sand_steel", "mu_steel_steel", "sand_steel_normal_share", "sand_steel_tangential_share",
        "normal_load_error_max", "steel_contacts", "sand_contacts", "breaks_during_shear",
        "fragments_off_plates_before", "fragments_off_plates_after", "fragment_drift", "fragment_spin",
        "rolling_resistance", "rolling_step_ratio"), "-"),
    "rolling_stiffness": "N m/rad",
    **dict.fromkeys(("angle_edges_deg", "projected_edges_deg", "angle", "rebound_angle"), "deg"),
    "threads": "-",
    # facts of a run (file attributes)
    **dict.fromkeys(("simulated_time", "process_wall_s"), "s"),
    **dict.fromkeys(("resumed_from_iteration", "checkpoint_reload_steps", "source_step", "servo_steps"), "steps"),
    **dict.fromkeys(("max_depth_bottom", "max_depth_top", "cloud_height", "cluster_height"), "m"),
    **dict.fromkeys(("plate_load", "unbalanced_force"), "N"),
    **dict.fromkeys(("compaction_speed", "unload_rest_speed"), "m/s"),
    **dict.fromkeys(("n_grid_spheres", "n_bottom", "n_top", "fragments", "events", "cluster_fragments",
                     "plate_contacts", "plates_touch", "overlap_ratio_p80", "overlap_ratio_max",
                     "onset_share_below_limit", "fragments_off_plates", "energy_residual_share",
                     "energy_release_share", "off_plates_mass_share", "cluster_solid_fraction", "traction_drift",
                     "steady", "cluster_after_unload_share", "grain_bonds_intact_share", "grain_bond_gap",
                     "second_cluster_after_unload_share", "large_clusters_after_unload"), "-"),
    "spread_r90": "m",
    "onset_load": "N",
}
SUFFIX_UNITS = (("_wall_s", "s"), ("_steps", "steps"))   # per-phase facts (settle_wall_s, compact_steps, ...)
NESTED_PREFIXES = ("crushing_",)     # the inputs of the run another one starts from (the shearing's crushing_hardness)


# what a stored quantity is, where its name alone needs the docs: the ``description``
# attribute of the datasets of these names (the last part of their path)
DESCRIPTIONS = {
    "phase": "phase of the scratch at each record: 0 press (the indenter settles under its load), 1 drag",
    "inside": "1 for the grid spheres whose centre lies under the sample box (they count for n_0 of the contact "
              "histograms), 0 outside",
    "contacts_hist": "per snapshot: number of grid spheres with k = 0, 1, ... grain contacts (last bin: k or more)",
    "angle_hist": "per snapshot: counts of grain-surface contact normals by elevation from the horizontal, in the "
                  "5 deg bins of angle_edges_deg (0-90 deg, 90 vertical)",
    "projected_hist": "per snapshot: counts of contact normals projected onto a vertical plane, as the paper plots "
                      "them, in the 5 deg bins of projected_edges_deg (0-180 deg, 90 vertical)",
    "ratio": "overlap / smaller radius of every sphere-sphere contact at the end of the run",
}


def file_unit(name: str, numeric: bool = True) -> str:
    """The unit of a stored quantity, by the last part of its dataset name or input key (``"snapshots/depth"`` is looked
    up as ``"depth"``): from :data:`FILE_UNITS` (or :data:`SUFFIX_UNITS`); else "unknown", or "-" when ``numeric`` is
    False (text, flags and None have no unit)."""
    leaf = name.rsplit("/", 1)[-1]
    for prefix in NESTED_PREFIXES:
        if leaf.startswith(prefix) and leaf[len(prefix):] in FILE_UNITS:
            leaf = leaf[len(prefix):]
    if leaf in FILE_UNITS:
        return FILE_UNITS[leaf]
    for suffix, unit in SUFFIX_UNITS:
        if leaf.endswith(suffix):
            return unit
    return "unknown" if numeric else "-"
