"""Inputs declared once (surfindent.models.inputs): every field of every scenario's Inputs
dataclass carries its spec, and from it come the checks, the options, the file's inputs and
their units, the read-back and the run names. None of these needs YADE."""
import argparse
import dataclasses
import math
import os

import pytest

from surfindent.cli import crushing as crushing_cli
from surfindent.cli import impact as impact_cli
from surfindent.cli import options
from surfindent.cli import shear as shear_cli
from surfindent.models import inputs as specs
from surfindent.models.units import TYPED_UNITS
from surfindent.samples.presets import PrepInputs
from surfindent.scenarios.calibration import CalibrationInputs, inputs_dict as calibration_inputs
from surfindent.scenarios.compression_scene import CompressionInputs
from surfindent.scenarios.crushing_scene import EARLIER_MODEL, CrushingInputs, earlier_model_options, inputs_dict, \
    inputs_from_dict
from surfindent.scenarios.flat_punch import PunchInputs
from surfindent.scenarios.impact import ImpactInputs
from surfindent.scenarios.scratch import ScratchInputs
from surfindent.scenarios.shearing import ShearInputs, inputs_from_flat
from surfindent.scenarios.shearing import inputs_dict as shear_inputs

INPUTS = (ImpactInputs, ScratchInputs, CompressionInputs, CalibrationInputs, CrushingInputs, ShearInputs, PunchInputs,
          PrepInputs)
EXAMPLES = {CompressionInputs: dict(sample="x.h5"), ShearInputs: dict(crushing=CrushingInputs())}


@pytest.mark.parametrize("cls", INPUTS, ids=lambda c: c.__name__)
def test_every_field_is_declared_and_its_default_passes_its_own_checks(cls):
    undeclared = [f.name for f in dataclasses.fields(cls) if specs.spec_of(f) is None]
    assert not undeclared
    cls(**EXAMPLES.get(cls, {}))          # __post_init__ runs specs.check
    for name, spec in specs.specs(cls).items():
        if spec.quantity is not None:
            assert spec.quantity.unit in TYPED_UNITS and spec.help, name


@pytest.mark.parametrize("cls", INPUTS, ids=lambda c: c.__name__)
def test_a_value_outside_a_fields_range_is_refused_with_its_unit(cls):
    for name, spec in specs.specs(cls).items():
        if spec.kind != "number":
            continue
        q = spec.quantity
        bad = q.to_si(q.high * 10 if math.isfinite(q.high) else q.low - 1)
        with pytest.raises(ValueError, match=rf"{name} .* is outside"):
            cls(**dict(EXAMPLES.get(cls, {}), **{name: bad}))
        with pytest.raises(ValueError, match=f"{name} must be a finite number"):
            cls(**dict(EXAMPLES.get(cls, {}), **{name: float("nan")}))


def test_a_choice_and_an_integer_are_checked_where_they_are_declared():
    with pytest.raises(ValueError, match=r"crushing: sand must be one of \('AT', 'GB'\), got 'XX'"):
        CrushingInputs(sand="XX")
    with pytest.raises(ValueError, match="crushing: hold_steps must be an integer >= 1, got 0"):
        CrushingInputs(hold_steps=0)
    with pytest.raises(ValueError, match="crushing: plate_size must be larger than the grain"):
        CrushingInputs(plate_size=1e-3)


def test_a_run_file_gives_back_the_inputs_it_was_written_with():
    c = CrushingInputs(sand="AT", wet=False, plate_size=15e-3, split="uneven", seed=3)
    flat = inputs_dict(c)
    assert flat["diameter"] == c.diameter and flat["target_force"] == c.target_force   # derived, stored too
    assert inputs_from_dict(flat) == c
    s = ShearInputs(dataclasses.replace(c, rolling_contacts="sand"), mu_sand_steel=0.6, rolling_resistance=0.1)
    back = inputs_from_flat(shear_inputs(s))
    assert back.crushing == s.crushing and back.mu_sand_steel == 0.6 and back.steel_friction == s.steel_friction
    cal = CalibrationInputs(loads=(100.0, 500.0))
    assert specs.from_flat(CalibrationInputs, calibration_inputs(cal), "calibration").loads == cal.loads


def test_a_file_without_a_newer_input_ran_with_its_default_and_another_scenarios_file_is_refused():
    flat = inputs_dict(CrushingInputs(release_speed=2.0))
    del flat["release_speed"]
    assert inputs_from_dict(flat) == CrushingInputs()
    with pytest.raises(ValueError, match="not a crushing run's inputs"):
        inputs_from_dict(specs.to_flat(ImpactInputs()))


def test_units_of_the_stored_inputs_are_SI():
    units = specs.units_of(ShearInputs)
    assert units["crushing_hardness"] == "Pa" and units["crushing_plate_size"] == "m"
    assert units["slip_distance"] == "m" and units["slip_speed"] == "m/s" and units["crushing_hold_steps"] == "steps"
    assert specs.units_of(CrushingInputs)["cohesion"] == "Pa" and specs.units_of(CrushingInputs)["sand"] == "-"


def test_the_command_line_types_a_field_in_its_unit_and_converts_it_once():
    ap = options.parser("test")
    options.add_inputs(ap, CrushingInputs)
    args = ap.parse_args(["--hardness", "6", "--plate-size", "15", "--pressure", "900", "--dry"])
    inputs = options.inputs_from(ap, CrushingInputs, args)
    assert inputs == CrushingInputs(hardness=6e9, plate_size=15e-3, wet=False)
    assert options.inputs_from(ap, CrushingInputs, ap.parse_args([])) == CrushingInputs()
    with pytest.raises(SystemExit):
        ap.parse_args(["--hardness", "6e9"])             # Pa typed where GPa is asked
    internal = [n for n, s in specs.specs(CrushingInputs).items() if not s.cli]
    assert "dt_safety" in internal and not any(hasattr(args, n) for n in internal)


def test_the_unsanded_references_plate_options_come_from_the_crushings_declaration():
    ap = options.parser("test")
    options.add_inputs(ap, CrushingInputs, group="plates", unset=True)
    args = ap.parse_args(["--hardness", "6"])
    assert options.inputs_from(ap, CrushingInputs, args, unset=True) == CrushingInputs(hardness=6e9)
    given = {a.dest for a in ap._actions if a.dest != "help"}
    assert given == {specs.option_name(n, s).replace("-", "_") for n, s in specs.specs(CrushingInputs).items()
                     if s.group == "plates"}


def test_run_names_are_made_from_the_fields_tags():
    assert crushing_cli.run_name(CrushingInputs()) == "GB_full_H2.5_wet"
    assert crushing_cli.run_name(CrushingInputs(plates="rigid", wet=False, preset="small", plate_size=15e-3,
                                                split="uneven", density_scaling=10)) == \
        "GB_small_rigid_dry_plate15_uneven_mass10"
    assert impact_cli.run_name(ImpactInputs()) == "impact_rs0.25_ov2_V20_H1.7"
    assert impact_cli.run_name(ImpactInputs(rs=0.15e-3, angle=45, rule="original")) == \
        "impact_rs0.15_ov2_V20_H1.7_angle45_original"
    assert impact_cli.run_name(ImpactInputs(plane=True)) == "impact_V20_plane"
    unsanded = ShearInputs(CrushingInputs(hardness=6e9), sanded=False, slip_speed=4.0, mu_sand_steel=0.2)
    assert shear_cli.run_name(argparse.Namespace(), unsanded) == "unsanded_full_H6_wet_mus0.2_v4"


def test_a_compression_of_a_given_sample_is_named_after_it_and_refuses_a_contradiction(tmp_path, monkeypatch, capsys):
    """--sand AT --sample GB_small_seed1.h5 ran the GB sample and named the file AT_full_...: the sample's sand,
    preset and seed name the run, and one given that differs from the sample's is refused in one line."""
    from surfindent.cli import compression as compression_cli
    from surfindent.samples import default_path
    monkeypatch.setattr(compression_cli, "OUT", str(tmp_path))
    sample = default_path("small", "GB", 1)
    args, inputs = compression_cli.parse(["--sample", sample, "--hardness", "5"])
    assert os.path.basename(args.out) == "GB_small_rs0.15_ov2_H5.h5" and inputs.sample == sample
    assert (args.sand, args.preset, args.seed) == ("GB", "small", 1)
    agreeing = compression_cli.parse(["--sample", sample, "--sand", "GB", "--preset", "small", "--seed", "1"])[0]
    assert agreeing.out == os.path.join(str(tmp_path), "compression", "GB_small_rs0.15_ov2_H5.h5")
    assert os.path.basename(compression_cli.parse(["--preset", "small"])[0].out) == "GB_small_rs0.15_ov2_H5.h5"
    for given in (["--sand", "AT"], ["--preset", "full"], ["--seed", "2"], ["--sand", "AT", "--seed", "3"]):
        with pytest.raises(SystemExit) as stop:
            compression_cli.parse(["--sample", sample, *given])
        err = capsys.readouterr().err.strip()
        assert stop.value.code == 2 and len(err.splitlines()) == 1, err
        assert f"{given[0]} {given[1]}" in err and "contradict" in err and "GB, preset small, seed 1" in err, err
    assert not os.listdir(os.path.join(str(tmp_path), "compression"))


def test_the_grain_diameter_is_an_input_of_the_crushing_from_its_declaration_alone():
    """One field (CrushingInputs.grain_diameter) gives the option, its unit and range, the run
    name, the file's input and unit, the read-back and the figure label."""
    from surfindent.reports.crushing_figures import label
    ap = options.parser("test")
    options.add_inputs(ap, CrushingInputs)
    inputs = options.inputs_from(ap, CrushingInputs, ap.parse_args(["--sand", "AT", "--grain-diameter", "1.54"]))
    assert inputs.diameter == pytest.approx(1.54e-3, rel=1e-15) and CrushingInputs(sand="AT").diameter == 1.25e-3
    assert crushing_cli.run_name(inputs) == "AT_d1.54_full_H2.5_wet"
    flat = inputs_dict(inputs)
    assert specs.units_of(CrushingInputs)["grain_diameter"] == "m" and flat["diameter"] == inputs.diameter
    assert inputs_from_dict(flat) == inputs
    assert label({"inputs": flat}) == "AT, H = 2.5 GPa, wet, d0 1.54 mm"
    with pytest.raises(SystemExit):
        ap.parse_args(["--grain-diameter", "1.54e-3"])      # metres typed where mm is asked


def test_the_earlier_models_options_give_the_earlier_model():
    """The command line of the committed runs' model (the scripts' tests run it) parses to EARLIER_MODEL's inputs, each
    value in its option's unit (the cohesion typed 1e+09 was read as 1e9 MPa)."""
    ap = options.parser("test")
    options.add_inputs(ap, CrushingInputs)
    typed = options.inputs_from(ap, CrushingInputs, ap.parse_args(earlier_model_options()))
    assert typed == CrushingInputs(**EARLIER_MODEL) != CrushingInputs()


def test_an_input_added_later_is_left_out_of_the_checkpoint_key_at_its_default():
    """The committed final states were written before grain_diameter and the agglomerate existed: with the earlier
    model's inputs (EARLIER_MODEL, whatever the defaults) the crushing's key is the one they were written with, and a
    given diameter is a new key."""
    later = ("grain_diameter", "release_budget", "unload", "unload_lift", "grain", "subsphere_diameter",
             "grain_bond_strength", "grain_bond_gap", "sand_contacts", "rolling_resistance", "rolling_contacts")
    earlier = CrushingInputs(**EARLIER_MODEL)
    old = {k: v for k, v in specs.to_flat(earlier).items() if k not in later}
    assert specs.key_of(earlier) == old
    assert specs.key_of(CrushingInputs(**EARLIER_MODEL, grain_diameter=1.2e-3))["grain_diameter"] == 1.2e-3
    shear = specs.key_of(ShearInputs(CrushingInputs()))
    assert "rolling_resistance" not in shear and "crushing_grain_diameter" not in shear
    free = CrushingInputs(rolling_contacts="sand")       # the fragments roll freely on the plates
    assert specs.key_of(ShearInputs(free, rolling_resistance=0.1))["rolling_resistance"] == 0.1


@dataclasses.dataclass(frozen=True)
class _Changed:
    """Inputs of a scenario whose ``contacts`` came after its first runs (they ran ``plain``), and whose default
    has since changed to ``damped``; ``eta`` came later too, at 0 then and now."""
    size: float = specs.number("mm", "a size", 0.1, 10.0).field(1e-3)
    speed: float = specs.number("m/s", "a speed", 0.1, 10.0).field(1.0)
    kind: str = specs.choice(("a", "b"), "a kind").field("a")
    contacts: str = specs.choice(("plain", "damped"), "contacts", added=True, before="plain").field("damped")
    eta: float = specs.number("-", "a coefficient", 0.0, 1.0, added=True).field(0.0)


def test_an_input_whose_default_changed_keeps_the_value_of_the_runs_before_it():
    """A run file or checkpoint written before ``contacts`` existed ran with ``plain``: it is read as plain, not as
    today's default, and only a plain run leaves the input out of its key (before ``Spec.before``, the key and the
    read-back both took the new default, so a new damped run would have resumed an old plain checkpoint)."""
    old_file = {"size": 2e-3, "speed": 1.0, "kind": "b"}
    assert specs.from_flat(_Changed, old_file, "test") == _Changed(size=2e-3, kind="b", contacts="plain")
    first = {"size": 1e-3, "speed": 1.0, "kind": "a"}
    assert specs.key_of(_Changed(contacts="plain")) == first
    assert specs.key_of(_Changed()) == dict(first, contacts="damped")
    assert specs.key_of(_Changed(eta=0.3)) == dict(first, contacts="damped", eta=0.3)
    assert specs.from_flat(_Changed, specs.to_flat(_Changed()), "test") == _Changed()


@pytest.mark.parametrize("cls", INPUTS, ids=lambda c: c.__name__)
def test_a_length_typed_in_metres_is_refused(cls):
    """A length option typed in metres instead of mm (its default's SI value, e.g. --slip-distance 0.0006 for 0.6 mm)
    lies outside the range and is refused before any work (--slip-distance 0.0006 gave a NaN traction, --path 0.00022
    a trivial run)."""
    for f in dataclasses.fields(cls):
        spec = specs.spec_of(f)
        if spec is None or not spec.cli or spec.kind != "number" or spec.quantity.unit != "mm" or f.default is None:
            continue
        q = specs.quantity_of(f.name, spec)
        with pytest.raises(ValueError, match="outside the plausible range"):
            q.check(repr(f.default))


def test_a_seed_is_an_integer_hdf5_stores_and_numpy_seeds_from():
    """--seed 18446744073709551616 was accepted: the whole run computed and was lost at the write (TypeError, no
    file). The seed's range is HDF5's int64, 0 to 2^63 - 1 (the command lines: tests/test_command_line.py)."""
    with pytest.raises(ValueError, match=f"seed must be an integer from 0 to {2**63 - 1}, got {2**63}"):
        CrushingInputs(seed=2**63)
    with pytest.raises(ValueError, match="seed must be an integer"):
        PrepInputs(seed=-1)
    ap = options.parser("test")
    options.add_inputs(ap, PrepInputs)
    with pytest.raises(SystemExit):
        ap.parse_args(["--seed", str(2**64)])


def test_the_largest_seed_is_written_and_read_back(tmp_path):
    import numpy as np

    from surfindent.io.hdf5 import write_results
    from surfindent.io.readers import read_run
    from surfindent.models.shared_inputs import SEED
    largest = CrushingInputs(seed=SEED.maximum).seed
    np.random.default_rng(largest)
    write_results(str(tmp_path / "run.h5"), {"force": np.zeros(2)}, inputs={"seed": largest})
    assert read_run(str(tmp_path / "run.h5"))["inputs"]["seed"] == largest
