"""Shearing the crushed sand (small preset, seconds to a minute): the friction of each contact kind, the traction
records against the plates' own loads, the normal load held by the servo, one fragment between rigid plates, the
unsanded reference, the peak measure, one-line errors, restart equivalence. The tests from a crushed state are in
the slow tier (the crushing they start from costs 35 s of CPU)."""
import dataclasses
import math
import os
import re
import shutil
import signal
import subprocess

import h5py
import numpy as np
import pytest
from file_checks import assert_self_described
from processes import KILL_AFTER_CHECKPOINT, checkpoint_step

from surfindent.io import checkpoint_files
from surfindent.scenarios import shearing
from surfindent.scenarios.crushing_scene import EARLIER_MODEL, CrushingInputs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPTS = os.path.join(ROOT, "scripts")
SMALL = dict(preset="small", hold_steps=2000, unload=False)        # the unloading test is the crushing tests'


# ---------------------------------------------------------------- no YADE

def test_the_peak_is_the_largest_mean_over_one_window_of_slip():
    """A square bump one window wide on a flat 0.2: the peak is the bump's 0.5 (the single
    records around it, 0.9 and -0.1, are not); a slip shorter than the window: the mean."""
    slip = np.arange(128) / 128          # [mm], exact in binary
    traction = np.full(len(slip), 0.2)
    traction[48:64] = 0.5
    traction[10], traction[11] = 0.9, -0.1
    assert shearing.peak_traction(slip, traction, 16 / 128) == pytest.approx(0.5, rel=1e-12)
    assert shearing.peak_traction(slip[:5], traction[:5], 0.1) == pytest.approx(np.mean(traction[:5]))
    assert math.isnan(shearing.peak_traction([], [], 0.1))


def test_the_steady_part_is_whole_grid_periods_in_the_last_half():
    """0.6 mm of slip on a 0.15 mm grid: the last two periods; 0.5 mm: the last one; shorter
    than a period: all of it."""
    assert shearing.steady_start(0.6e-3, 0.15e-3) == pytest.approx(0.3e-3, rel=1e-12)
    assert shearing.steady_start(0.5e-3, 0.15e-3) == pytest.approx(0.35e-3, rel=1e-12)
    assert shearing.steady_start(0.3e-3, 0.15e-3) == pytest.approx(0.15e-3, rel=1e-12)
    assert shearing.steady_start(0.1e-3, 0.15e-3) == 0.0


def test_the_means_per_grid_period_are_over_whole_periods_from_zero_slip():
    """Four quarters of 0.1, 0.3, 0.2 and 0.6 over 1 mm of slip, periods of 0.25 mm: their four
    values once the slip reaches 1 mm; the fourth, unfinished at 0.99 mm, left out."""
    slip = np.arange(129) / 128          # [mm], 0 .. 1, exact in binary
    traction = np.repeat([0.1, 0.3, 0.2, 0.6], 32)
    traction = np.append(traction, 5.0)  # the record at 1 mm begins the fifth period
    np.testing.assert_allclose(shearing.period_means(slip, traction, 0.25), [0.1, 0.3, 0.2, 0.6], rtol=1e-12)
    np.testing.assert_allclose(shearing.period_means(slip[:-1], traction[:-1], 0.25), [0.1, 0.3, 0.2], rtol=1e-12)
    assert len(shearing.period_means([], [], 0.25)) == 0


def test_a_load_share_is_the_ratio_of_the_sums_even_where_the_load_crosses_zero():
    """Sand carries 0.05 at every record while the whole swings -0.08 .. 0.28 around a mean of
    0.1: its share is 0.5 (the mean of the records' ratios, 0.14, is not)."""
    whole = np.array([0.1, 0.28, 0.1, -0.08] * 2)
    part = np.full(len(whole), 0.05)
    every = np.ones(len(whole), dtype=bool)
    assert shearing.load_share(part, whole, every) == pytest.approx(0.5, rel=1e-12)
    assert np.mean(part / whole) == pytest.approx(0.1384, abs=1e-4)
    assert math.isnan(shearing.load_share(part, whole, np.zeros(len(whole), dtype=bool)))


def test_shear_inputs_refuse_bad_values_and_take_the_steel_friction_of_the_wet_flag():
    wet, dry = CrushingInputs(**SMALL), CrushingInputs(wet=False, **SMALL)
    assert shearing.ShearInputs(wet).steel_friction == shearing.MU_STEEL_STEEL[True] == 0.1
    assert shearing.ShearInputs(dry).steel_friction == shearing.MU_STEEL_STEEL[False]
    assert shearing.ShearInputs(wet, mu_steel_steel=0.3).steel_friction == 0.3
    for bad, match in ((dict(slip_speed=0), "slip_speed"), (dict(slip_distance=-1e-3), "slip_distance"),
                       (dict(mu_sand_steel=-0.1), "mu_sand_steel"), (dict(mu_steel_steel=math.nan), "mu_steel_steel"),
                       (dict(rule="ploughing"), "rule"), (dict(rolling_resistance=-0.1), "rolling_resistance"),
                       (dict(rolling_resistance=0.1, sanded=False), "needs sand")):
        with pytest.raises(ValueError, match=match):
            shearing.ShearInputs(wet, **bad)
    # a state crushed with rolling resistance on the plates (the default) keeps it: a second law is refused
    with pytest.raises(ValueError, match="already resist rolling"):
        shearing.ShearInputs(wet, rolling_resistance=0.1)
    free = dataclasses.replace(wet, rolling_contacts="sand")         # fragments that roll freely on the plates
    assert shearing.ShearInputs(free, rolling_resistance=0.1).rolling_resistance == 0.1
    # free rolling needs a state whose contacts resist rolling, and is not given with a rolling resistance
    assert shearing.ShearInputs(wet, free_rolling=True).free_rolling
    for crushed, bad, match in ((dataclasses.replace(wet, rolling_resistance=0.0), {}, "roll freely already"),
                                (wet, dict(sanded=False), "free_rolling needs sand"),
                                (free, dict(rolling_resistance=0.1), "contradict")):
        with pytest.raises(ValueError, match=match):
            shearing.ShearInputs(crushed, free_rolling=True, **bad)


def _shear_command(*args):
    return ["/usr/bin/python3", os.path.join(SCRIPTS, "shear.py"), *args]


def test_the_command_refuses_a_bad_value_and_a_missing_run(tmp_path):
    """One line, status 2, before YADE starts."""
    p = subprocess.run(_shear_command("--unsanded", "--slip-speed", "0"), capture_output=True, text=True)
    assert p.returncode == 2 and "--slip-speed" in p.stderr and "Traceback" not in p.stderr
    p = subprocess.run(_shear_command("--from", str(tmp_path / "none.h5")), capture_output=True, text=True)
    assert p.returncode == 2 and "none.h5" in p.stderr and "Traceback" not in p.stderr


@pytest.mark.yade
def test_the_command_refuses_the_final_state_of_another_crushing_in_one_line(tmp_path):
    """A committed state read by another YADE (its scene layout is in the key) or after the crushing's inputs
    changed: one line that says what to do, not a traceback that says to delete the folder."""
    run_file = tmp_path / "GB.h5"
    shutil.copy(os.path.join(ROOT, "data", "states", "crushing", "GB_full_H2.5_wet.h5"), run_file)
    final = tmp_path / "GB.final"
    final.mkdir()
    (final / checkpoint_files.scene_name(10)).write_bytes(b"not a scene")
    checkpoint_files.write_records(str(final), 10, dict(what="crushing", written_by="another YADE"), {}, {}, {})
    p = subprocess.run(_shear_command("--from", str(run_file), "--out", str(tmp_path / "s.h5")), capture_output=True,
                       text=True)
    assert p.returncode == 2 and "Traceback" not in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and "final state of another crushing" in p.stderr
    assert "--final-state" in p.stderr and not (tmp_path / "s.h5").exists()


# ---------------------------------------------------------------- from a small crushing

def _crushing_command(out):
    return ["/usr/bin/python3", os.path.join(SCRIPTS, "crushing.py"), "--preset", "small", "--hold-steps", "2000",
            "--out", out, "--final-state", "--quiet"]


@pytest.fixture(scope="module")
def crushed(tmp_path_factory):
    """A small crushing's run file, with its final state beside it (RUN.final), at the preset's full load (it was
    crushed at 0.3 times the load while the step's instability sank its fragments 0.85 mm into the plates; at 0.3
    the plates no longer touch)."""
    out = str(tmp_path_factory.mktemp("crushed") / "GB_small.h5")
    subprocess.run(_crushing_command(out), check=True, capture_output=True)
    return out


@pytest.mark.yade
@pytest.mark.slow
def test_the_command_refuses_plate_options_with_a_crushing(crushed):
    p = subprocess.run(_shear_command("--from", crushed, "--hardness", "6"), capture_output=True, text=True)
    assert p.returncode == 2 and "--hardness" in p.stderr and "crushing's" in p.stderr


def _sanded(crushed, **kw):
    from surfindent.cli.outputs import final_state_folder
    from surfindent.io.readers import read_run
    from surfindent.scenarios.crushing_scene import inputs_from_dict
    inputs = shearing.ShearInputs(inputs_from_dict(read_run(crushed)["inputs"]), **kw)
    return shearing.Shearing(inputs, final_state_folder(crushed))


def _friction_by_kind(run):
    from yade import O
    steel = set(run.sc.bottom_ids) | set(run.sc.top_ids)
    kinds = {"steel": set(), "sand-steel": set(), "sand": set()}
    for i in O.interactions:
        if i.isReal:
            n = (i.id1 in steel) + (i.id2 in steel)
            kinds[{2: "steel", 1: "sand-steel", 0: "sand"}[n]].add(round(i.phys.tangensOfFrictionAngle, 12))
    return kinds


@pytest.mark.yade
@pytest.mark.slow
def test_every_contact_kind_gets_its_friction_and_new_contacts_too(crushed):
    """After the start: every sand-steel contact has tan(phi) = mu_sand_steel (the crushing
    gave them 0.4), and in the unsanded reference every steel-steel one mu_steel_steel; the
    Hertz-Mindlin functor gives new ones the same (its MatchMaker); sand-sand contacts keep
    the sand's own."""
    from surfindent.dem.engines import find_engine
    run = _sanded(crushed, mu_sand_steel=0.3, mu_steel_steel=0.15, slip_distance=5e-6)
    run.run()
    # the crushing's sand-steel rolling law (its default) goes on in the shearing, at the crushing's eta
    steel_laws = [f for f in find_engine("contacts").lawDispatcher.functors
                  if type(f).__name__ == "Law2_ScGeom_MindlinPhys_SandSteel"]
    assert [f.rollingResistance for f in steel_laws] == [run.inputs.crushing.rolling_resistance] != [0.0]
    kinds = _friction_by_kind(run)
    assert kinds["sand-steel"] == {0.3} and kinds["steel"] <= {0.15}
    assert kinds["sand"] <= {round(math.tan(run.sc.grain_material.frictionAngle), 12)}   # (none may touch)
    mindlin = next(f for f in find_engine("contacts").physDispatcher.functors
                   if type(f).__name__ == "Ip2_FrictMat_FrictMat_MindlinPhys")
    m, s = run.sc.steel_material.id, run.sc.grain_material.id
    assert math.tan(mindlin.frictAngle(m, m)) == pytest.approx(0.15, rel=1e-12)
    assert math.tan(mindlin.frictAngle(m, s)) == pytest.approx(0.3, rel=1e-12)
    unsanded = shearing.Shearing(shearing.ShearInputs(CrushingInputs(plate_size=2e-3, **SMALL), sanded=False,
                                                      mu_steel_steel=0.15, slip_distance=5e-6, hold_steps=100), None)
    unsanded.run()
    assert _friction_by_kind(unsanded) == {"steel": {0.15}, "sand-steel": set(), "sand": set()}


def _moments(run):
    """The rolling moments of the real contacts now, by kind: sand-sand (with their caps' levers) and sand-steel."""
    from yade import O
    steel = set(run.sc.bottom_ids) | set(run.sc.top_ids)
    sand, sand_steel, levers = [], [], []
    for i in O.interactions:
        if i.isReal and ((i.id1 in steel) + (i.id2 in steel)) == 0:
            sand.append(i.phys.momentBend.norm())
            levers.append(i.phys.rollingLimit)
        elif i.isReal and ((i.id1 in steel) + (i.id2 in steel)) == 1:
            sand_steel.append(i.phys.momentBend.norm())
    return np.array(sand), np.array(sand_steel), np.array(levers)


@pytest.mark.yade
@pytest.mark.slow
def test_free_rolling_takes_the_crushings_rolling_resistance_out_of_every_contact(crushed):
    """By default the crushed state's contacts keep their rolling moments into the slip (both kinds: some are not 0);
    with free_rolling no contact carries one after the first steps, the sand-sand caps are 0 in the contacts the
    state had and those the slip made, and the functors make no more."""
    from surfindent.dem.engines import find_engine
    kept = _sanded(crushed, slip_distance=5e-6)
    kept.run()
    sand, sand_steel, levers = _moments(kept)
    assert sand.max() > 0 and sand_steel.max() > 0 and levers.min() > 0
    free = _sanded(crushed, slip_distance=5e-6, free_rolling=True)
    free.run()
    sand, sand_steel, levers = _moments(free)
    assert len(sand) and len(sand_steel)
    assert sand.max() == 0 and sand_steel.max() == 0 and levers.max() == 0
    loop = find_engine("contacts")
    etas = {type(f).__name__: f.rollingResistance for f in list(loop.physDispatcher.functors)
            + list(loop.lawDispatcher.functors) if hasattr(f, "rollingResistance")}
    assert etas == {"Ip2_SandMat_SandMat_DampedSandPhys": 0.0, "Law2_ScGeom_MindlinPhys_SandSteel": 0.0}, etas


@pytest.fixture(scope="module")
def sheared(crushed):
    """0.3 mm of slip (two grid periods) from the small crushing, the records and the plates' own loads at the end."""
    from yade import O
    run = _sanded(crushed, slip_distance=0.3e-3, record_every=50)
    run.run()
    return dict(rec={k: np.asarray(v) for k, v in run.rec.items()}, measures=run.measures(),
                top_load=float(np.sum(run.sc.top.load)), target=run.inputs.crushing.target_force,
                top_fx=sum(O.forces.f(i)[0] for i in run.sc.top_ids))


@pytest.mark.yade
@pytest.mark.slow
def test_the_traction_records_are_the_plates_own_forces(sheared):
    """The last record's normal load (summed over the contacts by kind) is the flow rule's
    own load of the top plate (its spheres' total z forces) to round-off, and its tangential
    load the spheres' total x forces from YADE's ForceContainer; the kinds add up."""
    rec = sheared["rec"]
    assert rec["normal_load"][-1] == pytest.approx(sheared["top_load"], rel=1e-9)
    assert rec["tangential_load"][-1] == pytest.approx(-sheared["top_fx"], rel=1e-9, abs=1e-9 * rec["normal_load"][-1])
    np.testing.assert_allclose(rec["normal_sand_steel"] + rec["normal_steel_steel"], rec["normal_load"], rtol=1e-12)
    np.testing.assert_allclose(rec["tangential_sand_steel"] + rec["tangential_steel_steel"], rec["tangential_load"],
                               rtol=1e-9, atol=1e-9 * rec["normal_load"].max())
    assert rec["slip"][-1] >= 0.3e-3 and np.all(np.diff(rec["slip"]) > 0)


@pytest.mark.yade
@pytest.mark.slow
def test_the_servo_holds_the_normal_load_over_the_slip(sheared):
    """The mean normal load over the steady part (the last grid period of the slip) within 2 % of the crushing's
    target (the single records scatter: the grids' roughness passing, the fragments rolling;
    their largest deviation is a measure)."""
    m = sheared["measures"]
    assert m.normal_load_mean == pytest.approx(sheared["target"], rel=0.02)
    assert m.normal_load_error_max > 0 and m.slip >= 0.3e-3
    # the sand carries all of the load where the plates do not touch (the small agglomerate's, at the defaults)
    assert 0 < m.sand_steel_normal_share <= 1 and (m.sand_steel_normal_share < 1 or not m.plates_touch)
    assert m.breaks_during_shear >= 0


# ---------------------------------------------------------------- restart equivalence

def _script(out, ckpt, crushed):
    return _shear_command("--from", crushed, "--slip-distance", "0.1", "--out", out, "--checkpoint-dir", ckpt,
                          "--checkpoint-every", "1000", "--quiet")


@pytest.mark.yade
@pytest.mark.slow
def test_a_killed_shearing_resumes_to_the_same_result(tmp_path, crushed):
    """Killed right after its first checkpoint (SIGKILL), started again: the records and the
    plates equal an uninterrupted run's bit for bit (one thread)."""
    whole = str(tmp_path / "whole.h5")
    subprocess.run(_script(whole, str(tmp_path / "whole.ckpt"), crushed), check=True, capture_output=True)
    out, ckpt = str(tmp_path / "cut.h5"), str(tmp_path / "cut.ckpt")
    cut = subprocess.run(_script(out, ckpt, crushed), env=dict(os.environ, **{KILL_AFTER_CHECKPOINT: "1"}),
                         capture_output=True, timeout=900)
    assert cut.returncode == -signal.SIGKILL, cut.stderr
    step = checkpoint_step(ckpt)
    assert step is not None
    done = subprocess.run(_script(out, ckpt, crushed), check=True, capture_output=True, text=True)
    assert "resuming from the checkpoint at step" in done.stdout
    assert_self_described(whole)
    with h5py.File(whole, "r") as a, h5py.File(out, "r") as b:
        for name in ("slip", "traction", "normal_load", "normal_sand_steel", "iteration"):
            np.testing.assert_array_equal(a[name][()], b[name][()], err_msg=name)
        for name in ("bottom/depth", "top/depth", "bottom/depth_before", "fragments/position"):
            np.testing.assert_array_equal(a[name][()], b[name][()], err_msg=name)


@pytest.mark.yade
@pytest.mark.slow
def test_the_benchmark_prints_its_speed_and_projection(crushed):
    """scripts/bench_shear.py from the crushed state: its last line, and the slip it ran."""
    p = subprocess.run(["/usr/bin/python3", os.path.join(SCRIPTS, "bench_shear.py"), "--from", crushed,
                        "--seconds", "1"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    last = p.stdout.strip().splitlines()[-1]
    m = re.fullmatch(r"steps_per_s=(\S+) projected_run_h=(\S+)", last)
    assert m and float(m.group(1)) > 0 and float(m.group(2)) > 0
    assert "slip 0." in p.stdout


@pytest.mark.yade
@pytest.mark.slow
def test_one_rigid_fragment_sliding_between_rigid_plates_gives_the_contact_friction(tmp_path):
    """An unbreakable grain that cannot rotate, pressed between rigid plates (960 N) and
    sheared 0.15 mm: it slides, and the plate's traction is mu_sand_steel = 0.3 within 1 %
    (the grid's bumps tilt the contact normals: 1.7 % above mu on the 0.15 mm grid, 0.6 % on
    this 0.075 mm one and on a 0.05 mm one); all of the load goes through the fragment, held
    within 0.1 %."""
    from yade import O
    from surfindent.scenarios import crushing
    ci = CrushingInputs(**EARLIER_MODEL, preset="small", plates="rigid", sigma_ref=1e13, load_factor=0.05,
                        hold_steps=2000, unload=False, rs=0.075e-3)
    crushed = crushing.Crushing(ci).run()
    assert len(crushed.grain_ids()) == 1
    O.bodies[crushed.grain_ids()[0]].state.blockedDOFs = "XYZ"
    crushed.save_final_state(str(tmp_path / "final"))
    run = shearing.Shearing(shearing.ShearInputs(ci, mu_sand_steel=0.3, slip_distance=0.15e-3), str(tmp_path / "final"))
    run.run()
    m = run.measures()
    assert m.traction_steady == pytest.approx(0.3, rel=0.01)
    assert m.sand_steel_normal_share == 1.0 and not m.plates_touch
    assert m.normal_load_mean == pytest.approx(ci.target_force, rel=1e-3)


@pytest.mark.yade
@pytest.mark.slow
def test_a_grain_rolling_between_rigid_plates_carries_the_traction_of_its_rolling_resistance(tmp_path):
    """An unbreakable grain free to rotate between rigid plates (960 N), sheared: it rolls
    (spin and drift 1/2 of the slip speed). Without rolling resistance it carries no traction
    (below 1e-3; measured 2e-5); with eta = 0.2 every contact's rolling moment reaches its cap
    eta R_mean F_n, and the moments' balance on the grain, 2 F_t r_arm = 2 eta R_mean F_n with
    r_arm = R - delta/2 (YADE's lever of the contact force), gives F_t / F_n = eta R_mean / r_arm
    over the steady part, within 1 % (measured 0.4 %; it builds up over the first 0.2 mm: the
    elastic rolling stiffness 2.25 k_n (eta R_mean)^2)."""
    from yade import O
    from surfindent.scenarios import crushing
    rs = 0.075e-3
    ci = CrushingInputs(**EARLIER_MODEL, preset="small", plates="rigid", sigma_ref=1e13, load_factor=0.05,
                        hold_steps=2000, unload=False, rs=rs)
    crushed = crushing.Crushing(ci).run()
    (grain,) = crushed.grain_ids()
    crushed.save_final_state(str(tmp_path / "final"))
    for eta, slip in ((0.0, 0.15e-3), (0.2, 0.45e-3)):
        run = shearing.Shearing(shearing.ShearInputs(ci, mu_sand_steel=0.3, slip_distance=slip, rolling_resistance=eta),
                                str(tmp_path / "final"))
        run.run()
        m = run.measures()
        assert ("rolling_resistance" in run.key()) == (eta > 0)      # the keys of older checkpoints lack it
        half = len(run.rec["fragment_spin"]) // 2     # means over the second half: without any damping of the
        # contacts' shear (e_s = 1) the free grain's spin rings about its rolling value (std 0.1 at eta = 0)
        assert np.mean(run.rec["fragment_spin"][half:]) == pytest.approx(0.5, abs=0.02)
        assert np.mean(run.rec["fragment_drift"][half:]) == pytest.approx(0.5, abs=0.02)
        if eta == 0:
            assert abs(m.traction_steady) < 1e-3 and m.rolling_stiffness == 0.0
            continue
        contacts = [i for i in O.interactions if i.isReal and grain in (i.id1, i.id2)]
        radius = O.bodies[grain].shape.radius
        arm = radius - np.mean([i.geom.penetrationDepth for i in contacts]) / 2
        for i in contacts:
            assert i.phys.momentBend.norm() == pytest.approx(i.phys.maxBendPl * i.phys.normalForce.norm(), rel=1e-9)
        assert m.traction_steady == pytest.approx(eta * (radius + rs) / 2 / arm, rel=0.01)
        assert 0 < m.rolling_step_ratio < 0.1


@pytest.mark.yade
@pytest.mark.slow
def test_a_sliding_grain_grooves_the_plates_under_the_original_rule_and_not_under_the_adapted(tmp_path):
    """A locked cluster sliding: an unbreakable grain that cannot rotate, pressed into H = 2.5 GPa
    plates (192 N: a static indent 7 um deep) and sheared 0.6 mm (it slides 0.3 mm on each
    plate). The track beyond the start indent (x >= 0.15 mm): under the original rule deeper
    than the static indent (the ideal-plastic sliding sphere is twice as deep: measured 4-5
    times, 25-34 um, as the scratch tests' 2.5-3 times), under the adapted rule less than a
    tenth of it (measured 0.4 um: a sliding contact has no normal approach, as in the scratch
    tests)."""
    from yade import O
    from surfindent.scenarios import crushing
    ci = CrushingInputs(**EARLIER_MODEL, preset="small", sigma_ref=1e13, load_factor=0.01, hold_steps=2000,
                        unload=False)
    crushed = crushing.Crushing(ci).run()
    O.bodies[crushed.grain_ids()[0]].state.blockedDOFs = "XYZ"
    crushed.save_final_state(str(tmp_path / "final"))
    static = crushed.sc.bottom.plastic_disp.max()
    assert static > 5e-6
    track = {}
    for rule in ("original", "adapted"):
        run = shearing.Shearing(shearing.ShearInputs(ci, slip_distance=0.6e-3, rule=rule), str(tmp_path / "final"))
        run.run()
        groups = run.result().groups
        assert max(groups["bottom"]["depth_before"]) == pytest.approx(static, rel=1e-12)
        for plate in ("bottom", "top"):
            x, depth = (np.asarray(groups[plate][k]) for k in ("x", "depth"))
            ahead = x >= 0.15e-3 if plate == "bottom" else x <= -0.15e-3     # the top plate moves the other way
            track[rule, plate] = depth[ahead].max()
    for plate in ("bottom", "top"):
        assert track["original", plate] > static, track
        assert track["adapted", plate] < 0.1 * static, track


@pytest.mark.yade
@pytest.mark.slow
def test_the_unsanded_reference_is_the_contact_friction_at_any_slip_speed():
    """The plates alone (2 mm, 900 MPa, mu_steel_steel = 0.1) slid two grid periods at 1 and
    0.5 m/s: the steady tractions within 5 % of each other, each within 2 % of the contact
    friction (aligned grids at ov = 2 interlock too little to add a measurable roughness
    friction: measured 0.1001-0.1002), the whole load steel on steel."""
    steady = []
    for speed in (1.0, 0.5):
        ci = CrushingInputs(plate_size=2e-3, **SMALL)
        run = shearing.Shearing(shearing.ShearInputs(ci, sanded=False, slip_speed=speed, slip_distance=0.3e-3), None)
        run.run()
        m = run.measures()
        assert m.traction_steady == pytest.approx(0.1, rel=0.02)
        assert m.plates_touch and m.sand_steel_normal_share == 0.0
        assert m.normal_load_mean == pytest.approx(ci.target_force, rel=0.02)
        steady.append(m.traction_steady)
    assert steady[0] == pytest.approx(steady[1], rel=0.05)


def test_the_means_per_grid_period_of_a_run_file_take_its_plates_grid():
    """A run's records over two periods of its plates' grid (the small preset's), at 0.1 then
    0.3, with a record at zero slip (before the slip, left out): the two means, and the period."""
    from surfindent.reports.shear_summary import traction_per_period
    ci = CrushingInputs(**SMALL)
    p = ci.grid_spec().d
    inputs = dict(shearing.inputs_dict(shearing.ShearInputs(ci)))
    slip = np.concatenate([[0.0], (np.arange(1, 41) / 20) * p])
    traction = np.concatenate([[9.0], np.where(slip[1:] < p * (1 - 1e-9), 0.1, 0.3)])
    period, means = traction_per_period({"inputs": inputs, "slip": slip, "traction": traction})
    assert period == pytest.approx(p, rel=1e-12)
    np.testing.assert_allclose(means, [0.1, 0.3], rtol=1e-12)


def test_the_table_row_of_a_run_and_of_the_unsanded_reference():
    """The CSV row takes the shearing's and the crushing's inputs; the unsanded reference has no sand; a
    rolling-resistance run, one at another slip speed and one from a crushing with another seed say so in their
    columns and in their figure labels."""
    from surfindent.reports.shear_summary import COLUMNS, table_row
    # a crushing whose fragments roll freely on the plates (a shearing's rolling resistance needs one)
    crushed = CrushingInputs(hardness=6e9, rolling_contacts="sand", **SMALL)
    inputs = dict(shearing.inputs_dict(shearing.ShearInputs(crushed)))
    scalars = dict(traction_peak=0.31234, traction_steady=0.2, sand_steel_normal_share=0.75, plates_touch=False,
                   slip=0.5e-3, breaks_during_shear=3, wall_time_s=3600.4)
    row = table_row("GB_small_H6_wet_shear", {"inputs": inputs, "scalars": scalars})
    assert tuple(row) == COLUMNS
    assert row == dict(run="GB_small_H6_wet_shear", preset="small", sand="GB", hardness_GPa="6", wet=True,
                       rule="original", mu_sand_steel="0.4",
                       mu_steel_steel="0.1", traction_peak="0.3123", traction_steady="0.2000",
                       sand_steel_normal_share="0.7500", plates_touch=False, slip_mm="0.5000",
                       breaks_during_shear=3, wall_time_s="3600", rolling_resistance="0", slip_speed_m_s="1",
                       crushing_seed=1, crushing_rolling_resistance="0.3", free_rolling=False)
    from surfindent.reports.shear_figures import label
    rolling = dict(inputs, rolling_resistance=0.1)
    assert table_row("x", {"inputs": rolling, "scalars": scalars})["rolling_resistance"] == "0.1"
    assert label({"inputs": rolling}) == label({"inputs": inputs}) + ", rolling eta 0.1"
    faster = dict(inputs, slip_speed=2.0)
    assert table_row("x", {"inputs": faster, "scalars": scalars})["slip_speed_m_s"] == "2"
    assert label({"inputs": faster}) == label({"inputs": inputs}) + ", 2 m/s"
    repeat = dict(inputs, crushing_seed=2)
    assert table_row("x", {"inputs": repeat, "scalars": scalars})["crushing_seed"] == 2
    assert label({"inputs": repeat}) == label({"inputs": inputs}) + ", crushing seed 2"
    free = dict(shearing.inputs_dict(shearing.ShearInputs(dataclasses.replace(crushed, rolling_contacts="all"),
                                                          free_rolling=True)))
    assert table_row("x", {"inputs": free, "scalars": scalars})["free_rolling"] is True
    assert label({"inputs": free}) == label({"inputs": inputs}) + ", free rolling"
    unsanded = dict(inputs, sanded=False, crushing_plates="rigid")
    assert table_row("x", {"inputs": unsanded, "scalars": scalars})["sand"] == ""
    assert table_row("x", {"inputs": unsanded, "scalars": scalars})["hardness_GPa"] == ""


# ---------------------------------------------------------------- the summary and the figures (issue 44 items 3, 4, 15)

def _shear_run(k=0, preset="small", **given) -> dict:
    """A shearing run's content (as read_run gives it) of the inputs ``given``: a sawtooth traction over two grid
    periods of slip, about 0.15 + 0.01 k, its steady mean in the scalars."""
    ci = CrushingInputs(preset=preset, hold_steps=2000, unload=False)
    inputs = dict(shearing.inputs_dict(shearing.ShearInputs(ci, **given)))
    period = ci.grid_spec().d
    slip = np.linspace(0.0, 4 * period, 201)
    traction = 0.15 + 0.01 * k + 0.1 * ((slip / period) % 1 - 0.5)
    n = np.full_like(slip, 100.0)
    steady = slip >= shearing.steady_start(slip[-1], period)
    scalars = dict(traction_peak=0.2 + 0.01 * k, traction_steady=float(np.mean(traction[steady])),
                   sand_steel_normal_share=0.3, plates_touch=True, slip=float(slip[-1]), breaks_during_shear=0,
                   wall_time_s=10.0, steady=True, traction_drift=0.0)
    return dict(inputs=inputs, scalars=scalars, slip=slip, traction=traction, normal_load=n,
                normal_sand_steel=0.3 * n)


def _write_shear_file(path, run, complete=True):
    from surfindent.io.hdf5 import RunResult, write_run
    from surfindent.models.inputs import units_of
    records = {k: run[k] for k in ("slip", "traction", "normal_load", "normal_sand_steel")}
    write_run(str(path), RunResult(run["inputs"], units_of(shearing.ShearInputs), records, {}, run["scalars"],
                                   units=dict(shearing.UNITS)), complete=complete)


def test_the_shear_summary_names_each_run_and_its_preset_and_leaves_out_a_failed_one(tmp_path, capsys):
    """shear_runs.csv had no run name and no preset (its rows could not be told from each other), and a failed run's
    file was left out without a word. The small preset's rows say they are a smoke test."""
    from surfindent.cli import shear_figures
    from surfindent.io.tables import read_csv
    runs = tmp_path / "my_shears"
    runs.mkdir()
    _write_shear_file(runs / "GB_small_shear.h5", _shear_run(0))
    _write_shear_file(runs / "GB_small_shear_mus0.2.h5", _shear_run(1, mu_sand_steel=0.2))
    _write_shear_file(runs / "GB_small_shear_nan.h5", _shear_run(2), complete=False)
    assert shear_figures.main(["summarize", "--runs-dir", str(runs), "--out-dir", str(tmp_path / "report")]) == 0
    said = capsys.readouterr().out
    assert "GB_small_shear_nan.h5: left out, not marked complete (a failed" in said, said
    assert "GB_small_shear (small preset: a smoke test, not a physical result): traction peak 0.2000" in said, said
    rows = read_csv(str(tmp_path / "report" / "shear_runs.csv"))
    assert [(r["run"], r["preset"], r["mu_sand_steel"]) for r in rows] == \
        [("GB_small_shear", "small", "0.4"), ("GB_small_shear_mus0.2", "small", "0.2")]


def test_the_shear_figures_tell_twelve_runs_apart_and_mark_the_averaging_window(monkeypatch):
    """traction_vs_slip.png repeated colours (AT and GB 6 GPa both blue; dry and unsanded both orange), cut the legend
    off, and the sawtooth hid the steady value; traction_vs_share.png's reference lines looked alike. Now: twelve
    colours, each run's steady traction drawn over its shaded window, the legend under the axes inside the figure,
    one line style per pair of frictions, and the small preset's smoke-test note in the titles."""
    from matplotlib.colors import to_rgba
    from figure_checks import assert_legends_clear, assert_title_inside, keep_figures, title
    from surfindent.reports.shear_figures import share_figure, traction_figure
    drawn = keep_figures(monkeypatch)
    runs = [_shear_run(k, rule="adapted" if k % 2 else "original", mu_sand_steel=(0.2, 0.4, 0.6)[k % 3],
                       slip_speed=1.0 + k) for k in range(12)]
    traction_figure(runs, "unused.png")
    fig = drawn[-1]
    ax = fig.axes[0]
    curves = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]
    assert len({to_rgba(ln.get_color()) for ln in curves}) == 12
    steady = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 2]
    period = CrushingInputs(preset="small").grid_spec().d
    for run, ln in zip(runs, steady):
        np.testing.assert_allclose(ln.get_xdata(), [2 * period * 1e3, 4 * period * 1e3])
        assert ln.get_ydata()[0] == run["scalars"]["traction_steady"]
    # the window, shaded (a Polygon up to matplotlib 3.8, a Rectangle from 3.9)
    assert [np.min(np.atleast_2d(p.get_xy())[:, 0]) for p in ax.patches] == [pytest.approx(2 * period * 1e3)]
    assert_legends_clear(fig)
    assert title(fig).endswith("(small preset: a smoke test, not a physical result)")
    share_figure(runs, "unused.png")
    lines = [ln for ln in drawn[-1].axes[0].get_lines() if ln.get_linestyle() != "None"]
    assert len(lines) == 3 and len({ln.get_linestyle() for ln in lines}) == 3
    assert_legends_clear(drawn[-1])
    assert "smoke test" in title(drawn[-1])
    traction_figure([_shear_run(0, preset="full")], "unused.png")
    assert "smoke test" not in title(drawn[-1])
    traction_figure([_shear_run(0)], "unused.png")      # one run: everything in the title (it was cut at both ends)
    assert title(drawn[-1]).endswith("(small preset: a smoke test, not a physical result)")
    assert_title_inside(drawn[-1])


def test_a_shearing_of_the_small_preset_prints_that_it_is_a_smoke_test():
    from surfindent.cli import shear
    from surfindent.io.hdf5 import RunResult
    for preset in ("small", "full"):
        run = _shear_run(0, preset=preset)
        lines = shear.summary(RunResult(run["inputs"], {}, {}, scalars=dict(run["scalars"], steps=10)), 1.0)
        assert (lines[-1] == "small preset: a smoke test, not a physical result (--preset full is the run that "
                             "answers physical questions)") == (preset == "small"), lines
