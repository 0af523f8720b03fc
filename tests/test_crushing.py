"""Sand-grain crushing of a sphere grain (the earlier model, EARLIER_MODEL; small preset: at most three splits, a
minute): breakage conservation
(volume, mass, momentum, energy per event), the breakage limit, mirror symmetry of the plates, no fragment
through a plate, overlap ratios by hand, restart equivalence."""
import math
import os
import re
import signal
import subprocess

import h5py
import numpy as np
import pytest
from conftest import PREFIX
from file_checks import assert_self_described
from processes import KILL_AFTER_CHECKPOINT, checkpoint_step, whole_run

from surfindent.io.hdf5 import decode_attr
from surfindent.io.tables import read_csv
from surfindent.models import breakage_law as breakage
from surfindent.reports.crushing_figures import _history, figure_groups, label, psd_runs
from surfindent.scenarios import crushing
from surfindent.scenarios.crushing_scene import EARLIER_MODEL, earlier_model_options

pytestmark = pytest.mark.yade
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


# ---------------------------------------------------------------- the model, no YADE

@pytest.mark.parametrize("fraction", [0.5, 0.2, 0.9])
@pytest.mark.parametrize("axis", [(1.0, 0.0, 0.0), (0.3, -2.0, 0.7)])
def test_a_split_keeps_the_volume_inside_the_parent_along_its_axis(axis, fraction):
    """Two fragments of volume fractions f and 1 - f (R 2^(-1/3) each for halves): volumes
    summing to the parent's to round-off, each inside the parent and touching its surface, on
    the axis through its centre."""
    centre, radius = np.array([1.0, 2.0, 3.0]) * 1e-3, 0.5e-3      # a scene's millimetres
    c, r = breakage.split(centre, radius, axis, fraction)
    assert len(r) == breakage.FRAGMENTS == 2
    assert r[0]**3 == pytest.approx(fraction * radius**3, rel=1e-12)
    if fraction == 0.5:
        assert np.all(r == breakage.HALF_RADIUS_RATIO * radius)
    assert np.sum(r**3) == pytest.approx(radius**3, rel=1e-12)
    assert np.linalg.norm(c - centre, axis=1) + r == pytest.approx([radius, radius], rel=1e-12)
    u = np.asarray(axis) / np.linalg.norm(axis)
    np.testing.assert_allclose((c[0] - c[1]) / np.linalg.norm(c[0] - c[1]), u, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="direction"):
        breakage.split(centre, radius, (0, 0, 0))
    with pytest.raises(ValueError, match="fraction"):
        breakage.split(centre, radius, axis, 1.0)


def test_the_uneven_pattern_draws_its_fractions_in_its_bounds_and_halves_draw_nothing():
    """halves: 0.5 and the random state untouched (runs of the halves pattern stay as they
    were); uneven: uniform in [f_min, 1 - f_min] (mean 0.5 within 4 standard errors, both
    ends reached within 2 % of the range), the time step ratio f_min^(1/3)."""
    rng = np.random.default_rng(3)
    state = rng.bit_generator.state
    halves = breakage.BreakageLaw()
    assert halves.draw_fraction(rng) == 0.5 and rng.bit_generator.state == state
    assert halves.dt_ratio == breakage.HALF_RADIUS_RATIO
    uneven = breakage.BreakageLaw(pattern="uneven", min_fraction=0.125)
    f = np.array([uneven.draw_fraction(rng) for _ in range(4000)])
    assert f.min() >= 0.125 and f.max() <= 0.875
    assert f.min() < 0.125 + 0.02 * 0.75 and f.max() > 0.875 - 0.02 * 0.75
    assert abs(f.mean() - 0.5) < 4 * 0.75 / math.sqrt(12 * len(f))
    assert uneven.dt_ratio == pytest.approx(0.5, rel=1e-12)
    for bad in (dict(pattern="thirds"), dict(min_fraction=0.0), dict(min_fraction=0.6)):
        with pytest.raises(ValueError, match="pattern|min_fraction"):
            breakage.BreakageLaw(**bad)


def test_the_characteristic_stresses_of_many_grains_and_their_minor_directions():
    """The vectorised form against the single-grain one, and the split axis of a diametral
    test: perpendicular to the load (the least compressive direction)."""
    f, r = 100.0, 0.5e-3
    volume = 4 / 3 * math.pi * r**3
    diametral = (np.outer((0, 0, -f), (0, 0, r)) + np.outer((0, 0, f), (0, 0, -r))) / volume
    rng = np.random.default_rng(2)
    random = rng.normal(size=(5, 3, 3)) * 1e6
    sigma, minor = breakage.characteristic_stresses(np.concatenate([diametral[None], random]))
    assert sigma[0] == pytest.approx(f / (2 * r)**2, rel=1e-12) and abs(minor[0][2]) < 1e-12
    for k in range(5):                       # (pi/6)(sigma_1 - sigma_3) of the symmetric part, one by one
        eigen = np.linalg.eigvalsh(0.5 * (random[k] + random[k].T))
        assert sigma[k + 1] == pytest.approx(math.pi / 6 * (eigen[-1] - eigen[0]), rel=1e-12)


def test_strength_has_the_weibull_size_effect_and_the_limit():
    p = breakage.BreakageLaw()
    assert p.sigma_0(2e-3) == pytest.approx(37.5e6)
    assert p.sigma_0(1e-3) == pytest.approx(37.5e6 * 2**(3 / 3.3))          # smaller is stronger
    rng = np.random.default_rng(1)
    draws = np.array([p.draw_strength(1.54e-3, rng) for _ in range(20000)])
    # 37 % (1/e) survive sigma_0, half survive sigma_0 (ln 2)^(1/m)
    assert np.mean(draws > p.sigma_0(1.54e-3)) == pytest.approx(math.exp(-1), abs=0.01)
    assert np.median(draws) == pytest.approx(p.sigma_0(1.54e-3) * math.log(2)**(1 / 3.3), rel=0.02)
    assert p.draw_strength(0.5 * p.d_limit, rng) == math.inf


def test_characteristic_stress_is_f_over_d2_in_a_diametral_test_and_zero_under_pressure():
    f, r = 100.0, 0.5e-3
    volume = 4 / 3 * math.pi * r**3
    # two opposite forces F on the poles (force on the grain, lever to the contact point)
    diametral = (np.outer((0, 0, -f), (0, 0, r)) + np.outer((0, 0, f), (0, 0, -r))) / volume
    iso = (sum(np.outer(-f * n, r * n) for n in np.eye(3)) + sum(np.outer(f * n, -r * n) for n in np.eye(3))) / volume
    sigma, _ = breakage.characteristic_stresses(np.stack([diametral, iso]))
    assert sigma[0] == pytest.approx(f / (2 * r)**2, rel=1e-12) and sigma[1] == pytest.approx(0.0, abs=1e-6)


def test_a_break_in_a_loaded_pack_creates_no_elastic_energy():
    """A sand grain pressed by two steel spheres (Hertz-Mindlin) and touching two sand grains
    (the sand law), broken along y: after one step of 1e-15 s (the contacts form, nothing
    moves), the scene's elastic energy is the event's elastic_after, no more than before
    (the parent's contacts held it), and the fragments' sand contacts hold none."""
    from yade import O, utils
    from surfindent.dem.bodies import frict_mat, sand_mat
    from surfindent.dem.grain_breaker import GrainBreaker
    from surfindent.dem.contacts import contact_energy
    from surfindent.dem.engines import sand_engines
    from surfindent.models.materials import GB_SAND, STEEL
    steel, sand = frict_mat(STEEL), sand_mat(GB_SAND, 1e9)
    O.materials.append([steel, sand])
    r, rq = 0.3e-3, 0.15e-3
    grain = O.bodies.append(utils.sphere((0, 0, 0), r, material=sand, fixed=True))
    others = O.bodies.append([utils.sphere((0, 0, s * (r + rq - 2e-6)), rq, material=steel, fixed=True)
                              for s in (-1, 1)] +
                             [utils.sphere((s * (2 * r - 1e-6), 0, 0), r, material=sand, fixed=True) for s in (-1, 1)])
    O.engines = sand_engines()
    O.dt = 1e-15
    O.step()
    for b in others[2:]:                      # load the sand contacts too: press the neighbours in
        p = O.bodies[b].state.pos
        O.bodies[b].state.pos = (p[0] * (1 - 2e-3), 0, 0)
    O.step()

    def energy():
        return sum(contact_energy(i, True) for i in O.interactions if i.isReal)
    before = energy()
    assert before > 0 and len([i for i in O.interactions if i.isReal]) == 4
    grains = GrainBreaker(breakage.BreakageLaw(), sand, steel, np.random.default_rng(1))
    grains.register([grain])
    grains.break_grain(grain, direction=(0, 1, 0))
    O.step()
    e = grains.events[0]
    assert e["elastic_before"] == pytest.approx(before, rel=1e-12)
    assert energy() == pytest.approx(e["elastic_after"], rel=1e-6) and energy() < before
    sand_ids = set(e["fragments"]) | set(others[2:])
    assert all(contact_energy(i, True) == 0 for i in O.interactions
               if i.isReal and i.id1 in sand_ids and i.id2 in sand_ids)


def test_the_load_is_the_pressure_over_the_plates_or_over_the_grain():
    """900 MPa over the paper's 1 cm x 1 cm plates: 90 kN; over the GB grain's cross-section
    pi (1.54 mm)^2 / 4: 1,676 N; the small preset's plates are 3 grain diameters wide (AT's sphere grain); a
    plate narrower than the grain is refused."""
    full = crushing.CrushingInputs()
    assert full.load_on == "plates" and full.plate_side == 10e-3
    assert full.target_force == pytest.approx(90e3, rel=1e-12)
    grain = crushing.CrushingInputs(load_on="grain")
    assert grain.target_force == pytest.approx(900e6 * math.pi * 1.54e-3**2 / 4, rel=1e-12)
    small = crushing.CrushingInputs(preset="small", sand="AT", grain="sphere", load_factor=1.2)
    assert small.plate_side == pytest.approx(3 * 1.25e-3) and small.target_force == pytest.approx(
        1.2 * 900e6 * (3 * 1.25e-3)**2, rel=1e-12)
    with pytest.raises(ValueError, match="plate_size"):
        crushing.CrushingInputs(plate_size=1e-3)
    with pytest.raises(ValueError, match="load_on"):
        crushing.CrushingInputs(load_on="wheel")


@pytest.mark.parametrize("wet", [True, False])
def test_the_plates_touch_with_the_conditions_steel_friction_and_sand_with_table_2s(wet):
    """Steel-steel contacts between the plates take the shearing's steel-steel friction (0.1 wet, 0.35
    dry), sand-steel contacts Table 2's steel value 0.4 (the smaller of the pair): the plates pressed
    into each other (no grain), then the grain pressed onto the bottom plate, one step each."""
    from yade import O
    from surfindent.models.materials import STEEL_STEEL_FRICTION
    from surfindent.scenarios import crushing_scene

    def frictions(sc, pair):
        O.step()
        return {round(i.phys.tangensOfFrictionAngle, 12) for i in O.interactions if i.isReal and pair(i)}

    inputs = crushing.CrushingInputs(**EARLIER_MODEL, preset="small", wet=wet)
    sc = crushing_scene.build(inputs, with_grain=False)
    for i in sc.top_ids:
        O.bodies[i].state.pos -= (0, 0, 0.2 * O.bodies[i].shape.radius)
    top, bottom = set(sc.top_ids), set(sc.bottom_ids)
    steel = frictions(sc, lambda i: {i.id1, i.id2} & top and {i.id1, i.id2} & bottom)
    assert steel == {STEEL_STEEL_FRICTION[wet]} and STEEL_STEEL_FRICTION == {True: 0.1, False: 0.35}
    sc = crushing_scene.build(inputs)
    O.bodies[sc.grain_ids[0]].state.pos -= (0, 0, 0.01 * inputs.diameter)
    assert frictions(sc, lambda i: sc.grain_ids[0] in (i.id1, i.id2)) == {0.4}


# ---------------------------------------------------------------- one small run

@pytest.fixture(scope="module", params=["halves", "uneven"])
def small_run(request):
    """The small preset, indentable plates, wet, each fragment pattern, at 0.3 of the preset's load (5.8 kN: its three
    breaks come below 3.6 kN, and the rest of a run to the full 19.2 kN, 166,000 steps, was the plates sinking 0.47
    mm into the grid under four fragments); the results taken before the scene is reset."""
    c = crushing.Crushing(crushing.CrushingInputs(**EARLIER_MODEL, preset="small", hold_steps=2000, load_factor=0.3,
                                                  split=request.param)).run()
    from yade import O
    bottom_z = min(O.bodies[i].state.pos[2] for i in c.sc.bottom_ids)
    top_z = max(O.bodies[i].state.pos[2] for i in c.sc.top_ids)
    frag = [O.bodies[i] for i in c.grain_ids()]
    return dict(events=c.breaker.events, measures=c.measures(), results=c.result(), split=request.param,
                d_limit=c.inputs.breakage_law().d_limit,
                frag_pos=np.array([tuple(b.state.pos) for b in frag]), frag_r=np.array([b.shape.radius for b in frag]),
                plate_half=c.inputs.plate_side / 2,
                bottom_z=bottom_z, top_z=top_z, target=c.inputs.target_force,
                load=c.rec["load_top"][-1], gap=c.gap(), recorded_gap=c.rec["gap"][-1])


@pytest.mark.slow
def test_breakage_conserves_volume_mass_and_momentum_and_creates_no_energy(small_run):
    """Per event: the fragments' volume and mass are the parent's (to round-off), momentum too;
    kinetic + elastic energy after (the fragments' new steel contacts; their sand contacts
    start at their rest overlap) is at most the energy before (the parent's kinetic energy and
    its contacts' elastic energy). Over the run: the fragments hold the grain's volume. The
    uneven pattern's fragments take their drawn share of the mass."""
    ev = small_run["events"]
    assert len(ev) >= 2
    for e in ev:
        if small_run["split"] == "halves":
            assert e["fraction"] == 0.5
        else:
            assert 0.125 <= e["fraction"] <= 0.875 and e["fraction"] != 0.5
        assert e["volume_after"] == pytest.approx(e["volume_before"], rel=1e-12)
        assert e["mass_after"] == pytest.approx(e["mass_before"], rel=1e-14)
        np.testing.assert_allclose(e["momentum_after"], e["momentum_before"], rtol=1e-12,
                                   atol=1e-12 * max(1e-30, np.abs(e["momentum_before"]).max()))
        assert e["kinetic_after"] <= e["kinetic_before"] * (1 + 1e-12)
        assert e["kinetic_after"] + e["elastic_after"] <= (e["kinetic_before"] + e["elastic_before"]) * (1 + 1e-12)
    assert small_run["measures"].solid_volume_ratio == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_array_equal(small_run["results"].groups["events"]["fraction"], [e["fraction"] for e in ev])


@pytest.mark.slow
def test_the_unloading_test_measures_the_bonded_clusters_and_puts_the_loaded_scene_back(small_run):
    """After the hold the top plate is lifted 0.5 mm and the scene rests: wet, the bonds hold the pieces together
    (more than the heaviest piece in the largest bonded cluster). Then the loaded scene is back: the fragments where
    the run file has them, the plates' gap as last recorded."""
    r = small_run["results"]
    heaviest = float(np.max(small_run["frag_r"] ** 3) / np.sum(small_run["frag_r"] ** 3))
    assert r.scalars["cluster_after_unload_share"] > heaviest + 0.1
    np.testing.assert_array_equal(small_run["frag_pos"], r.groups["fragments"]["position"])
    assert small_run["gap"] == small_run["recorded_gap"]


def test_the_clusters_mass_shares_come_heaviest_first():
    """Three clusters of 2, 3 and 2.5 kg: shares 3, 2.5, 2 over 7.5, the largest first; no spheres, none."""
    from surfindent.models import clusters
    shares = clusters.mass_shares([0, 0, 1, 2, 2, 2], [1.0, 1.0, 3.0, 1.0, 1.0, 0.5])
    np.testing.assert_allclose(shares, np.array([3.0, 2.5, 2.0]) / 7.5, rtol=1e-15)
    assert len(clusters.mass_shares([], [])) == 0


@pytest.mark.slow
def test_the_first_break_is_at_the_grains_strength_and_fragments_below_the_limit_never_break(small_run):
    ev = small_run["events"]
    assert ev[0]["stress"] >= ev[0]["strength"] and ev[0]["stress"] < 1.2 * ev[0]["strength"]
    assert all(2 * e["radius"] >= small_run["d_limit"] for e in ev)
    assert small_run["measures"].fragments == len(ev) + 1


@pytest.mark.slow
def test_the_plates_reach_the_target_load_and_no_fragment_passes_through_a_plate(small_run):
    """Every fragment over the plates lies between them; one squeezed out past their edges
    (the uneven pattern's light pieces can be: measured 1 of 10 at 18 m/s) has left the
    experiment and is counted as off the plates."""
    assert small_run["load"] == pytest.approx(small_run["target"], rel=0.02)
    pos, m = small_run["frag_pos"], small_run["measures"]
    over = np.max(np.abs(pos[:, :2]), axis=1) <= small_run["plate_half"]
    z = pos[over, 2]
    assert over.sum() >= len(pos) / 2 and np.all(z > small_run["bottom_z"]) and np.all(z < small_run["top_z"])
    assert m.fragments_off_plates >= (~over).sum()
    assert m.max_depth_bottom > 0 and m.iv_bottom > 0 and m.cluster_fragments >= 1


@pytest.mark.slow
def test_the_records_carry_the_wall_time_and_the_file_the_inertial_number(small_run):
    """The run's cost along its records (wall_time, never decreasing, at most the run's) and the
    quasi-static check: the largest inertial number of the closing, finite and below 0.1."""
    wall, scalars = np.asarray(small_run["results"].datasets["wall_time"]), small_run["results"].scalars
    assert wall[0] >= 0 and np.all(np.diff(wall) >= 0) and wall[-1] <= scalars["wall_time_s"] + 1e-9
    assert 0 < scalars["inertial_number_max"] < 0.1


def test_mass_scaling_lengthens_the_step_and_shortens_the_periods():
    """Density x16: the time step x4 (the fragments' and the cap's), the periods /4, so they
    stay the same in simulated time. Whether a scaled run is the real-mass one is measured by
    the full runs (docs/validation.md), not assumed."""
    from yade import O
    inputs = crushing.CrushingInputs(**EARLIER_MODEL, preset="small", density_scaling=16.0)
    assert inputs.steps(inputs.check_every) == 25 and inputs.steps(inputs.hold_steps) == 5000
    dt = {}
    for k in (1.0, 16.0):
        crushing.build(crushing.CrushingInputs(**EARLIER_MODEL, preset="small", density_scaling=k))
        O.step()
        dt[k] = O.dt
    assert dt[16.0] == pytest.approx(4 * dt[1.0], rel=1e-9)


def test_a_symmetric_load_indents_top_and_bottom_equally():
    """An unbreakable grain pressed by both plates closing at half the speed each (to a load on
    the grain, so that the plates do not touch): the scene is symmetric about the mid-plane, so
    both plates indent alike."""
    c = crushing.Crushing(crushing.CrushingInputs(**EARLIER_MODEL, preset="small", sigma_ref=1e15, symmetric=True,
                                                  load_on="grain", hold_steps=500, load_factor=0.3,
                                                  unload=False)).run()
    m = c.measures()
    assert m.events == 0 and m.max_depth_bottom > 10e-6
    assert m.max_depth_top == pytest.approx(m.max_depth_bottom, rel=1e-6)
    assert m.iv_top == pytest.approx(m.iv_bottom, rel=1e-6)


def test_overlap_ratio_of_two_spheres_by_hand():
    """Radii 1 mm and 0.5 mm, centres 1.4 mm apart: overlap 0.1 mm over the smaller radius
    (steel spheres: Hertz-Mindlin). Two sand spheres found at that overlap carry no force:
    their elastic overlap is 0; pressed by another 0.05 mm, 0.1."""
    from yade import O, utils
    from surfindent.dem.bodies import frict_mat, sand_mat
    from surfindent.dem.contacts import sphere_overlap_ratios
    from surfindent.dem.engines import sand_engines
    from surfindent.models.materials import GB_SAND, STEEL
    for material, first, second in ((frict_mat(STEEL), 0.2, 0.3), (sand_mat(GB_SAND, 0.0), 0.0, 0.1)):
        O.reset()
        O.materials.append(material)
        a, b = O.bodies.append([utils.sphere((0, 0, 0), 1e-3, material=material, fixed=True),
                                utils.sphere((1.4e-3, 0, 0), 0.5e-3, material=material, fixed=True)])
        O.engines = sand_engines()
        O.dt = 1e-12
        O.step()
        assert sphere_overlap_ratios() == pytest.approx([first], rel=1e-9, abs=1e-12)
        O.bodies[b].state.pos = (1.35e-3, 0, 0)
        O.step()
        assert sphere_overlap_ratios([b]) == pytest.approx([second], rel=1e-9)


def _script(out, ckpt):
    return ["yade", "-n", "-x", os.path.join(ROOT, "scripts", "crushing.py"), "--preset", "small", "--hold-steps",
            "2000", *earlier_model_options(), "--out", out, "--checkpoint-dir", ckpt, "--checkpoint-every", "10000",
            "--quiet"]


@pytest.fixture(scope="module")
def whole_crushing(tmp_path_factory):
    """HDF5 file of an uninterrupted small crushing by the script."""
    return whole_run(tmp_path_factory, _script, "whole.h5")


@pytest.mark.slow
def test_a_killed_run_resumes_to_the_same_result(tmp_path, whole_crushing):
    """Kill a run right after its second checkpoint (SIGKILL, as a crash), start the same command again: the records
    and the plates equal an uninterrupted run's, bit for bit (one thread). Between the two,
    scripts/bench_crushing.py measures from the cut run's checkpoint and leaves it as it was.
    The two processes see different git commits (a stand-in git on PATH): the file records the
    one the run started with and the resume's step and commit (it recorded the last one's)."""
    whole = whole_crushing
    out, ckpt = str(tmp_path / "cut.h5"), str(tmp_path / "cut.ckpt")

    def git_says(commit):
        folder = tmp_path / commit
        folder.mkdir()
        (folder / "git").write_text(f"#!/bin/sh\necho {commit}\n")
        (folder / "git").chmod(0o755)
        return dict(os.environ, PATH=f"{folder}:{os.environ['PATH']}")

    cut = subprocess.run(_script(out, ckpt), env=dict(git_says("aaaa111"), **{KILL_AFTER_CHECKPOINT: "2"}),
                         capture_output=True, timeout=900)
    assert cut.returncode == -signal.SIGKILL, cut.stderr
    assert checkpoint_step(ckpt) == 20000
    before = {name: open(os.path.join(ckpt, name), "rb").read() for name in os.listdir(ckpt)}
    run_args = _script(out, ckpt)
    bench_args = [*run_args[4:run_args.index("--out")], "--checkpoint", ckpt, "--profile", whole, "--seconds", "1"]
    bench = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "bench_crushing.py"), *bench_args],
                           capture_output=True, text=True, env=dict(os.environ, YADE_PREFIX=PREFIX))
    assert bench.returncode == 0, bench.stderr
    assert re.search(r"^start: \d+ steps from step 0 ", bench.stdout, re.M), bench.stdout
    assert re.search(r"^step20000: \d+ steps from step 20000 ", bench.stdout, re.M), bench.stdout
    assert re.fullmatch(r"steps_per_s=\S+ breakage_share=0\.\d+ projected_full_run_h=\d\S* phases=start,step20000",
                        bench.stdout.strip().splitlines()[-1])
    assert {name: open(os.path.join(ckpt, name), "rb").read() for name in os.listdir(ckpt)} == before
    other = [a if a != "10000" else "5000" for a in _script(out, ckpt)]      # another --checkpoint-every
    refused = subprocess.run(other, capture_output=True, text=True, timeout=300)
    assert refused.returncode == 2 and "--checkpoint-every" in refused.stderr.strip().splitlines()[-1], refused.stderr
    assert {name: open(os.path.join(ckpt, name), "rb").read() for name in os.listdir(ckpt)} == before
    done = subprocess.run([*_script(out, ckpt), "--final-state"], check=True, capture_output=True, text=True,
                          env=git_says("bbbb222-dirty"))
    assert "resuming from the checkpoint at step" in done.stdout
    from surfindent.cli.outputs import final_state_folder
    finished = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "bench_crushing.py"),
                               *bench_args[:bench_args.index("--checkpoint")], "--checkpoint", final_state_folder(out),
                               "--seconds", "1"],
                              capture_output=True, text=True, env=dict(os.environ, YADE_PREFIX=PREFIX))
    assert finished.returncode == 2 and "is of a finished run" in finished.stderr.strip().splitlines()[-1], \
        finished.stderr
    assert_self_described(whole)
    with h5py.File(whole, "r") as a, h5py.File(out, "r") as b:
        assert decode_attr(a["versions"].attrs["resumes"]) == []
        assert b["versions"].attrs["git_commit"] == "aaaa111"
        assert b["versions"].attrs["git_uncommitted_changes"] == "no"
        assert decode_attr(b["versions"].attrs["resumes"]) == [
            dict(step=20000, git_commit="bbbb222-dirty", git_uncommitted_changes="yes")]
        reloads = [np.asarray(decode_attr(f.attrs["checkpoint_reload_steps"])).tolist() for f in (a, b)]
        assert reloads[0] == reloads[1] and 20000 in reloads[1] and set(np.diff(reloads[0])) == {10000}
        assert a["inputs"].attrs["checkpoint_every"] == b["inputs"].attrs["checkpoint_every"] == 10000
        for name in ("gap", "load_top", "iv_bottom", "n_fragments", "iteration"):
            np.testing.assert_array_equal(a[name][()], b[name][()], err_msg=name)
        np.testing.assert_array_equal(a["bottom/depth"][()], b["bottom/depth"][()])
        np.testing.assert_array_equal(a["fragments/position"][()], b["fragments/position"][()])


def test_the_bench_takes_no_profile_of_another_models_run_under_todays_name():
    """The committed GB_full_H2.5_wet was the earlier model's run (one sphere that splits, about an hour) under the
    name today's defaults (an agglomerate, 7-10 h) give: the benchmark projected an agglomerate's cost over its steps.
    The profile's inputs are now compared: none differ for the run itself, each one that does is named."""
    import dataclasses
    from surfindent.cli.bench_crushing import profile_differences
    from surfindent.io.readers import read_run
    from surfindent.scenarios.crushing_scene import inputs_from_dict
    committed = os.path.join(ROOT, "data", "states", "crushing", "GB_full_H2.5_wet.h5")
    theirs = inputs_from_dict(read_run(committed)["inputs"])
    assert profile_differences(theirs, theirs) == []
    other = dataclasses.replace(theirs, grain="agglomerate" if theirs.grain == "sphere" else "sphere", seed=7)
    assert profile_differences(theirs, other) == [f"grain: {theirs.grain}", f"seed: {theirs.seed}"]


@pytest.mark.slow
def test_the_bench_at_todays_defaults_says_why_it_projects_nothing():
    """Run at the defaults for a second: while the committed run of that name is of another model (the earlier one's,
    today), no projection, and the line says why (it printed projected_full_run_h from the sphere run's steps)."""
    from surfindent.cli.bench_crushing import profile_differences
    from surfindent.io.readers import read_run
    from surfindent.scenarios.crushing_scene import inputs_from_dict
    committed = inputs_from_dict(read_run(os.path.join(ROOT, "data", "states", "crushing", "GB_full_H2.5_wet.h5"))
                                 ["inputs"])
    bench = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "bench_crushing.py"), "--seconds", "1"],
                           capture_output=True, text=True, timeout=300, env=dict(os.environ, YADE_PREFIX=PREFIX),
                           cwd=ROOT)
    assert bench.returncode == 0, bench.stderr
    lines = bench.stdout.strip().splitlines()
    if not profile_differences(committed, crushing.CrushingInputs()):      # today's run committed: projected over it
        assert re.fullmatch(r"steps_per_s=\S+ breakage_share=\S+ projected_full_run_h=\d\S* phases=start", lines[-1])
        return
    said = r"no projection: no run profile \(data/states/crushing/GB_full_H2\.5_wet\.h5 is a run of other inputs " \
        r"\(grain: sphere, .*\); --profile gives one\)"
    assert any(re.fullmatch(said, line) for line in lines), lines
    assert re.fullmatch(r"steps_per_s=\S+ breakage_share=\S+ projected_full_run_h=nan phases=start", lines[-1]), lines


def test_the_bench_projection_integrates_the_cost_per_step_over_the_profile():
    """Two recorded intervals of 100 steps at 1 and 3 fragments, phases measured at 1 fragment (100 steps/s)
    and 3 (50 steps/s): 100 x 0.01 + 100 x 0.02 = 3 s; at 2 fragments the cost is interpolated (0.015 s),
    beyond the last phase held (a lower bound)."""
    from surfindent.cli.bench_crushing import projected_seconds
    assert projected_seconds([100, 200], [1, 3], [1, 3], [100, 50]) == pytest.approx(3.0, rel=1e-12)
    assert projected_seconds([100, 200], [1, 2], [3, 1], [50, 100]) == pytest.approx(2.5, rel=1e-12)
    assert projected_seconds([100, 200], [1, 9], [1, 3], [100, 50]) == pytest.approx(3.0, rel=1e-12)


def file_inputs(**given) -> dict:
    """The inputs a run file of these inputs holds (the others at their defaults)."""
    return crushing.inputs_dict(crushing.CrushingInputs(**given))


def test_fig14_puts_load_speed_and_seed_variants_in_their_own_figure_beside_the_run_they_vary():
    def run(sand, plates, hardness=2.5e9, wet=True, load=1.0, speed=0.5, **more):
        return {"time": np.linspace(0.0, 1e-3, 3),     # arrays first, as in a summary (they broke `in`)
                "inputs": file_inputs(sand=sand, plates=plates, hardness=hardness, wet=wet, load_factor=load,
                                      approach_speed=speed, **more)}
    runs = {"GB_H2.5": run("GB", "indentable", density_scaling=1.0),
            "GB_H2.5_old": run("GB", "indentable", hold_steps=5000),
            "GB_rigid": run("GB", "rigid"), "GB_dry": run("GB", "indentable", wet=False),
            "GB_load0.8": run("GB", "indentable", load=0.8, density_scaling=1.0),
            "GB_speed": run("GB", "indentable", speed=0.25), "AT_rigid": run("AT", "rigid"),
            "GB_seed2": run("GB", "indentable", seed=2, density_scaling=1.0)}
    groups = figure_groups(runs)
    names = {k: sorted(n for n, r in runs.items() if any(r is x for x in v)) for k, v in groups.items()}
    assert names == {"AT": ["AT_rigid"], "GB": ["GB_H2.5", "GB_H2.5_old", "GB_dry", "GB_rigid"],
                     "GB_sensitivity": ["GB_H2.5", "GB_load0.8", "GB_seed2", "GB_speed"]}
    assert label(runs["GB_speed"]) == "GB, H = 2.5 GPa, wet, approach 0.25 m/s"
    assert label(runs["GB_load0.8"]) == "GB, H = 2.5 GPa, wet, load x 0.8"
    assert label(runs["GB_seed2"]) == "GB, H = 2.5 GPa, wet, seed 2"      # a repeat with other strengths


def test_fig14_history_row_draws_each_run_in_its_legend_colour_in_every_panel():
    """A run without contacts draws no overlap histogram: the later runs' histograms took
    its colour, so the shared legend (from the breakage panel) named the wrong curves."""
    from matplotlib.colors import to_rgba
    from matplotlib.figure import Figure

    def run(plates, ratios, wet=True):
        t = np.linspace(0.0, 1e-3, 5)
        return {"time": t, "gap": 1e-3 - t / 2, "n_breaks": np.arange(5), "load_top": 1e3 * t, "iv_bottom": 1e-12 * t,
                "overlap": {"ratio": np.asarray(ratios)},
                "inputs": file_inputs(plates=plates, wet=wet)}
    runs = [run("rigid", []), run("indentable", [0.01, 0.05, 0.2]), run("rigid", [0.02, 0.1], wet=False)]
    last = Figure().subplots(1, 4)
    _history(last, runs)
    handles, labels = last[1].get_legend_handles_labels()
    legend = {lab: to_rgba(h.get_color()) for h, lab in zip(handles, labels)}
    assert len(legend) == 3 and len(set(legend.values())) == 3
    hist = {p.get_label(): to_rgba(p.get_edgecolor()) for p in last[0].patches}
    assert len(hist) == 2 and all(hist[lab] == legend[lab] for lab in hist)
    for ax in last[2:]:
        drawn = {ln.get_label(): to_rgba(ln.get_color()) for ln in ax.get_lines() if not ln.get_label().startswith("_")}
        assert drawn == legend


def test_fig14_draws_the_breakage_events_against_the_closing_gap():
    """Against time, a run at half the approach speed was stretched to twice the length;
    against the gap [mm] its breaks fall on those of the faster run when the breakage is
    quasi-static (docs/validation.md)."""
    from matplotlib.figure import Figure
    t = np.linspace(0.0, 2e-3, 5)
    runs = [{"time": t * k, "gap": 1.2e-3 - 0.25 * t, "n_breaks": np.arange(5), "load_top": t, "iv_bottom": t,
             "overlap": {"ratio": np.array([0.01])},
             "inputs": file_inputs(approach_speed=0.5 / k)} for k in (1, 2)]
    last = Figure().subplots(1, 4)
    _history(last, runs)
    lines = last[1].get_lines()
    assert len(lines) == 2
    for ln in lines:
        np.testing.assert_allclose(ln.get_xdata(), (1.2e-3 - 0.25 * t) * 1e3)
        np.testing.assert_array_equal(ln.get_ydata(), np.arange(5))
    left, right = last[1].get_xlim()
    assert left > right and "gap" in last[1].get_xlabel() and "[mm]" in last[1].get_xlabel()


def test_a_small_preset_crushing_says_it_is_a_smoke_test_when_printed_and_in_fig14(monkeypatch):
    """The small crushing (4 fragments, 620 um indents) indents deeper on harder plates, and its output looked like a
    result: its printed summary and Fig. 14's title now say it is a smoke test (issue 44 item 4); a full run's do
    not."""
    from figure_checks import assert_title_inside, keep_figures, title
    from surfindent.cli import crushing as command
    from surfindent.io.hdf5 import RunResult
    from surfindent.reports.crushing_figures import fig14
    drawn = keep_figures(monkeypatch)
    scalars = dict(steps=10, wall_time_s=1.0, fragments=4, events=3, max_depth_bottom=6.2e-4, max_depth_top=6e-4,
                   iv_bottom=6.6e-9, cluster_length=2.8e-3, plates_touch=True, cluster_after_unload_share=math.nan)
    xy = np.linspace(-2e-3, 2e-3, 5)
    plate = dict(x=xy, y=0 * xy, depth=np.full(5, 1e-5))
    t = np.linspace(0.0, 1e-3, 3)
    for preset in ("small", "full"):
        inputs = file_inputs(preset=preset)
        lines = command.summary(RunResult(inputs, {}, {}, scalars=scalars), 1.0)
        assert ("small preset: a smoke test, not a physical result (--preset full is the run that answers physical "
                "questions)" in lines) == (preset == "small"), lines
        fig14([dict(inputs=inputs, scalars=scalars, bottom=plate, top=plate, gap=t, time=t, n_breaks=t, load_top=t,
                    iv_bottom=t, overlap=dict(ratio=np.array([0.01, 0.02])),
                    fragments=dict(position=np.zeros((1, 3)), radius=np.array([5e-4])))], "unused.png")
        assert title(drawn[-1]).endswith("(small preset: a smoke test, not a physical result)") == (preset == "small")
        assert_title_inside(drawn[-1])
    # an agglomerate's panel from above draws its spheres; its title counted them as fragments
    agglomerate = dict(position=np.zeros((3, 3)), radius=np.full(3, 4e-5), fragment=np.array([0, 0, 1]))
    fig14([dict(inputs=inputs, scalars=dict(scalars, fragments=2), bottom=plate, top=plate, gap=t, time=t, n_breaks=t,
                load_top=t, iv_bottom=t, overlap=dict(ratio=np.array([0.01, 0.02])), fragments=agglomerate)],
          "unused.png")
    assert drawn[-1].axes[1].get_title().startswith("3 spheres of 2 fragments from above")


def test_the_crushing_summary_takes_any_folder_and_names_the_files_it_leaves_out(tmp_path, capsys):
    """A folder of a user's runs under any names: the crushing is summarized; a shearing's file there (read as a
    crushing, it stopped the summary with a traceback) and a file cut short are named and left out; fig14 without a
    summary in --out-dir is a one-line error, not the committed runs drawn in its place (issue 44 item 3)."""
    import shutil
    from surfindent.cli import crushing_figures
    from surfindent.errors import UserError
    runs = tmp_path / "my crushings"
    runs.mkdir()
    shutil.copy(os.path.join(ROOT, "data", "states", "crushing", "GB_full_H2.5_wet.h5"), runs / "mine.h5")
    shutil.copy(os.path.join(ROOT, "data", "results", "shear", "runs", "GB_H2.5_wet_v4.h5"), runs / "a_shearing.h5")
    data = open(runs / "mine.h5", "rb").read()
    (runs / "killed.h5").write_bytes(data[:len(data) // 2])
    assert crushing_figures.main(["summarize", "--runs-dir", str(runs), "--out-dir", str(tmp_path / "report")]) == 0
    said = capsys.readouterr().out
    assert "1 runs in" in said and "killed.h5: left out, not marked complete" in said, said
    assert "a_shearing.h5: left out, not a crushing run" in said, said
    assert [r["run"] for r in read_csv(str(tmp_path / "report" / "crushing_runs.csv"))] == ["mine"]
    with pytest.raises(UserError, match="no summary .*give --committed"):
        crushing_figures.main(["fig14", "--out-dir", str(tmp_path / "empty")])


def test_the_readme_shows_its_small_preset_examples_as_the_smoke_tests_they_are():
    """Every README section with a small-preset crushing or shearing shows, in its printed output, the line that says
    it is a smoke test (issue 44 item 4)."""
    readme = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    small = [part for part in readme.split("\n### ")
             if re.search(r"scripts/(crushing|shear)\.py [^`\n]*--preset small", part)]
    assert len(small) == 2, [part.splitlines()[0] for part in small]
    for part in small:
        assert "\nsmall preset: a smoke test, not a physical result (--preset full is the run that answers physical " \
               "questions)\n" in part, part.splitlines()[0]


@pytest.mark.slow
def test_the_summary_and_fig14_read_a_run_file(tmp_path, whole_crushing):
    """crushing_figures.py summarize + fig14 on a small run's file (the script's, the resume test's uninterrupted
    run): the CSV row holds its numbers (the summary failed on the run files' text group input_units: h5py cannot
    store numpy text arrays)."""
    import shutil
    runs = tmp_path / "runs"
    runs.mkdir()
    run = str(runs / "GB_small_H2.5_wet.h5")
    shutil.copy(whole_crushing, run)
    fig = [os.path.join(ROOT, "scripts", "crushing_figures.py")]
    for what in (["summarize", "--runs-dir", str(runs)], ["fig14"]):
        subprocess.run(fig + what + ["--out-dir", str(tmp_path / "report")], check=True, capture_output=True)
    rows = read_csv(str(tmp_path / "report" / "crushing_runs.csv"))
    with h5py.File(run, "r") as f:
        assert len(rows) == 1 and int(rows[0]["fragments"]) == int(f.attrs["fragments"])
        assert rows[0]["load_on"] == "plates" and rows[0]["plates"] == "indentable"
        assert float(rows[0]["solid_volume_ratio"]) == pytest.approx(1.0, abs=1e-4)
    assert (tmp_path / "report" / "fig14_GB.png").stat().st_size > 10_000


def test_the_size_figure_takes_the_main_runs_and_the_pattern_variants_once():
    """Of a summary with a default GB run, its load and uneven-pattern variants and an AT run:
    the default runs of both sands and the uneven variant once (it is also beside the default
    run in GB's sensitivity figure), not the load variant; runs named (--runs) are drawn as
    named."""
    def run(sand, **more):
        return {"inputs": file_inputs(sand=sand, **more)}
    runs = {"GB": run("GB"), "GB_load": run("GB", load_factor=1.2), "GB_uneven": run("GB", split="uneven"),
            "AT": run("AT")}
    chosen = psd_runs(figure_groups(runs))
    assert [(r["inputs"]["sand"], r["inputs"]["split"], r["inputs"]["load_factor"]) for r in chosen] == \
        [("AT", "halves", 1.0), ("GB", "halves", 1.0), ("GB", "uneven", 1.0)]
    assert psd_runs({"selected": [runs["GB_uneven"], runs["GB"]]}) == [runs["GB_uneven"], runs["GB"]]
