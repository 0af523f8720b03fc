"""The grain as an agglomerate of bonded spheres (surfindent.dem.agglomerate, ``--grain agglomerate``): the pack keeps
the grain's volume whatever the thread count, a grain bond counts until it breaks, and a crushing of one keeps its
energy books and its room (the crushing issue's acceptance: residual within 5 % of the plates' work, the cluster's
solid fraction at most 0.95), its fragments the clusters its intact bonds hold."""
import os
import signal
import subprocess

import numpy as np
import pytest
from conftest import PREFIX
from processes import KILL_AFTER_CHECKPOINT, checkpoint_step

from surfindent.dem import agglomerate
from surfindent.scenarios import crushing, crushing_scene

pytestmark = pytest.mark.yade
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# the small preset's default grain: a 0.4 mm agglomerate of 80 um spheres (64 spheres, 104 bonds) on 1.2 mm plates,
# 900 MPa over them, lifted 0.05 mm in the unloading test
SMALL = dict(preset="small", hold_steps=2000)


def test_the_pack_holds_the_grains_volume_and_one_seed_gives_one_pack_on_any_thread_count(monkeypatch):
    """The spheres' volume is the grain's (to round-off), the pack centred, its envelope larger than the grain; the
    same seed gives the same pack when the caller's YADE runs on two threads (the pack is made on one: on two, YADE's
    randomDensePack gave 667 and 663 spheres for one seed), another seed another pack."""
    c, r = agglomerate.dense_pack(0.4e-3, 80e-6, seed=3, gap=1.02)
    assert np.sum(r ** 3) == pytest.approx((0.2e-3) ** 3, rel=1e-12)
    np.testing.assert_allclose(c.mean(axis=0), 0, atol=1e-15)
    assert 0.2e-3 < agglomerate.envelope_radius(c, r) < 0.3e-3 and 40 < len(r) < 130
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    c2, r2 = agglomerate.dense_pack(0.4e-3, 80e-6, seed=3, gap=1.02)
    np.testing.assert_array_equal(c, c2)
    np.testing.assert_array_equal(r, r2)
    _, r3 = agglomerate.dense_pack(0.4e-3, 80e-6, seed=4, gap=1.02)
    assert len(r3) != len(r) or not np.array_equal(r3, r)


def test_every_sphere_of_the_pack_is_bonded_into_the_one_grain():
    """The pack's rattlers (caged spheres without a neighbour within the bonding gap: 4 of 660 in this 0.8 mm grain)
    are left out, so that the unbroken grain is one fragment; the kept spheres still hold the grain's volume."""
    from surfindent.models import clusters
    c, r = agglomerate.dense_pack(0.8e-3, 80e-6, seed=1, gap=1.02)
    labels = clusters.cluster_labels(len(r), agglomerate.bond_pairs(c, r, 1.02))
    assert labels.max() == 0 and 600 < len(r) < 700
    assert np.sum(r ** 3) == pytest.approx((0.4e-3) ** 3, rel=1e-12)


def test_a_grain_bond_counts_until_it_breaks_and_a_wet_bond_on_its_pair_does_not():
    """A bond of the built agglomerate pulled apart breaks (its pair leaves the fragment); pushed back into contact
    the pair gets a wet bond (the wet conditions' strength, not the grain bond's), which does not make it one
    fragment again. The rest hold: one fragment of all but the sphere pulled away."""
    from yade import O
    inputs = crushing.CrushingInputs(**SMALL)
    sc = crushing_scene.build(inputs)
    bonds = sc.grain_bonds
    assert bonds.update() == len(bonds.pairs) and len(np.unique(bonds.fragment_labels(sc.grain_ids))) == 1
    counts = np.bincount(bonds.pairs.ravel())
    a, b = next((int(a), int(b)) for a, b in bonds.pairs if counts[b] == 1)    # b: a sphere held by this bond only
    home = O.bodies[b].state.pos
    O.bodies[b].state.pos = home + (O.bodies[b].state.pos - O.bodies[a].state.pos) * 0.2
    O.step()
    assert bonds.update() == len(bonds.pairs) - 1
    O.step()                    # the broken bond's contact, open, ends
    O.bodies[b].state.pos = O.bodies[b].state.pos * 0 + home
    O.bodies[b].state.vel = (0, 0, 0)
    for _ in range(3):
        O.step()
    i = O.interactions[a, b]
    assert i.isReal and i.phys.bonded and i.phys.normalStrength != bonds.strengths[0]       # a wet bond
    assert bonds.update() == len(bonds.pairs) - 1
    labels = bonds.fragment_labels(sc.grain_ids)
    assert len(np.unique(labels)) == 2 and np.sum(labels == labels[sc.grain_ids.index(b)]) == 1


def test_an_agglomerate_is_refused_in_one_line_when_its_spheres_are_too_large():
    with pytest.raises(ValueError, match="subsphere_diameter must be at most a third of the grain"):
        crushing.CrushingInputs(**dict(SMALL, subsphere_diameter=0.2e-3))


CHECKPOINT_EVERY = 100_000     # steps; the checkpoints' reloads are part of a run's path


@pytest.fixture(scope="module")
def agglomerate_run(tmp_path_factory):
    """The small agglomerate crushing, wet; what the tests read of its scene taken before the scene is reset, and its
    final state (``scene["final"]``)."""
    from yade import O
    run = crushing.Crushing(crushing.CrushingInputs(**SMALL)).run()
    ids = run.grain_ids()
    scene = dict(ids=ids, radii=np.array([O.bodies[i].shape.radius for i in ids]), events=list(run.breaker.events),
                 pairs=run.sc.grain_bonds.pairs.copy(), intact=run.sc.grain_bonds.intact.copy(),
                 target=run.inputs.target_force, diameter=run.inputs.diameter,
                 final=str(tmp_path_factory.mktemp("agglomerate") / "final"))
    result = run.result()
    run.save_final_state(scene["final"])
    return scene, result, run._books()


@pytest.mark.slow
def test_an_agglomerate_crushing_keeps_its_books_and_its_room(agglomerate_run):
    """The books close within 5 % of the plates' work (measured -2.8 %; the split sphere with the default release,
    test_energy: far outside), nothing was released, the cluster's solid fraction is at most 0.95 (measured 0.80:
    the pack's pores are room), the spheres keep the grain's volume (no sphere splits)."""
    scene, result, books = agglomerate_run
    s = result.scalars
    assert books["work_in"] > 0 and books["release"] == 0 and scene["events"] == []
    assert abs(s["energy_residual_share"]) < 0.05, books
    assert s["cluster_solid_fraction"] <= 0.95
    assert s["solid_volume_ratio"] == pytest.approx(1.0, rel=1e-12)


@pytest.mark.slow
def test_without_numerical_damping_damped_sand_contacts_keep_the_books_and_the_grain_where_plain_ones_blow_it_apart():
    """NewtonIntegrator's damping 0, wet. Plain sand contacts (no viscous damping; the shear force kept while the
    shear stiffness falls) create energy and blow the grain apart (measured: residual -23 %, every sphere off the
    plates). Damped ones (Table 2's e_n 0.5 in the sand-sand contacts, the shear force falling with its stiffness)
    keep the books within 5 % (measured -0.8 %) and most of the mass between the plates (measured 99 %). With wet
    bonds of 1 GPa r², free rolling, as measured (with 100 MPa bonds 19 % of this small grain's mass left the
    plates)."""
    earlier = dict(SMALL, damping=0.0, rolling_resistance=0.0, cohesion=1e9, unload=False)
    plain = crushing.Crushing(crushing.CrushingInputs(**dict(earlier, sand_contacts="plain"))).run().result()
    assert plain.scalars["energy_residual_share"] < -0.1 and plain.scalars["off_plates_mass_share"] > 0.5
    damped = crushing.Crushing(crushing.CrushingInputs(**dict(earlier, sand_contacts="damped")))
    damped = damped.run().result().scalars
    assert abs(damped["energy_residual_share"]) < 0.05
    assert damped["off_plates_mass_share"] < 0.1 and damped["max_depth_bottom"] > 0


@pytest.mark.slow
def test_an_agglomerates_fragments_are_the_clusters_of_its_intact_bonds(agglomerate_run):
    """Recounted from the scene: the fragments (union of the intact grain bonds) hold the grain's volume, their number
    and percentiles are the file's, the breaks are the broken bonds; the grain broke (more than one fragment, fewer
    than the spheres), the load reached the target."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from surfindent.models import fragment_sizes
    scene, result, _ = agglomerate_run
    s, ids = result.scalars, scene["ids"]
    index = {b: k for k, b in enumerate(ids)}
    kept = np.array([(index[a], index[b]) for a, b in scene["pairs"][scene["intact"]]], dtype=int).reshape(-1, 2)
    n, labels = connected_components(coo_matrix((np.ones(len(kept)), (kept[:, 0], kept[:, 1])),
                                                shape=(len(ids), len(ids))), directed=False)
    d = 2 * np.cbrt(np.bincount(labels, weights=scene["radii"] ** 3))
    assert 1 < n < len(ids) and s["fragments"] == n
    assert np.sum(d ** 3) == pytest.approx(scene["diameter"] ** 3, rel=1e-12)
    np.testing.assert_allclose([s["d10"], s["d50"], s["d90"]], fragment_sizes.mass_percentiles(d), rtol=1e-12)
    in_file = result.groups["fragments"]        # the run file's spheres and their fragments give the same sizes
    np.testing.assert_allclose(np.sort(fragment_sizes.fragment_diameters(in_file["radius"], in_file["fragment"])),
                               np.sort(d), rtol=1e-12)
    broken = len(scene["pairs"]) - int(scene["intact"].sum())
    assert s["events"] == broken == result.datasets["n_breaks"][-1] and result.datasets["n_fragments"][-1] == n
    assert s["grain_bonds_intact_share"] == pytest.approx(scene["intact"].mean(), rel=1e-12)
    assert abs(result.datasets["load_top"][-1] / scene["target"] - 1) < crushing.HOLD_BAND


@pytest.mark.slow
def test_a_wet_agglomerate_holds_together_unloaded_and_a_dry_one_less(agglomerate_run):
    """The unloading test: wet, the fragments' wet bonds keep the greater part of the mass in one bonded cluster (the
    tests' wet clusters survived unloading); dry only the grain bonds left intact join spheres. At bonds of 1 GPa r²
    (the default since the plates' contacts resist rolling: the module's wet run; at 100 MPa, the criterion's value
    with free rolling on the plates, this 0.4 mm grain of 64 spheres kept only 0.28: docs/validation.md "The wet
    bonds' strength")."""
    assert crushing.CrushingInputs(**SMALL).cohesion == 1e9
    _, wet, _ = agglomerate_run
    dry = crushing.Crushing(crushing.CrushingInputs(**dict(SMALL, wet=False))).run().result()
    assert wet.scalars["cluster_after_unload_share"] > 0.5
    assert dry.scalars["cluster_after_unload_share"] < wet.scalars["cluster_after_unload_share"] - 0.2
    # dry, only the grain bonds join spheres, and the lift can break some but join none: the unloaded clusters are
    # pieces of the loaded scene's fragments, so the largest is at most the heaviest fragment and the two largest at
    # most the two heaviest (mass shares from the spheres' radii: one density). Equal on Debian 12 (no bond broke in
    # the lift); on Debian 13 (YADE 2025.2.0) the second-largest cluster was 0.2245 against the fragment's 0.2373.
    # The large clusters (at least 5 % of the mass) count the two largest where they are large.
    frag = dry.groups["fragments"]
    masses = np.bincount(frag["fragment"], weights=frag["radius"] ** 3)
    shares = np.sort(masses)[::-1] / np.sum(masses)
    first, second = dry.scalars["cluster_after_unload_share"], dry.scalars["second_cluster_after_unload_share"]
    assert 0 < first <= shares[0] * (1 + 1e-9) and 0 < second <= first
    assert first + second <= (shares[0] + shares[1]) * (1 + 1e-9)
    assert dry.scalars["large_clusters_after_unload"] >= (first >= crushing.LARGE_CLUSTER_SHARE) + \
        (second >= crushing.LARGE_CLUSTER_SHARE)
    assert dry.scalars["unload_rest_speed"] >= 0


@pytest.mark.slow
def test_a_killed_agglomerate_crushing_resumes_with_its_bonds_and_its_vtk_files(tmp_path):
    """Killed right after its second checkpoint (SIGKILL, as a crash), after bonds broke, and started again, the
    script's run ends as its uninterrupted run did (one thread, the same checkpoints, bit for bit): the broken bonds
    stay broken (the checkpoint keeps them), the records, the fragments and the unloading test the same. Both write
    VTK files every 5000 steps: the same files, byte for byte, the kill and the resume notwithstanding, and the
    uninterrupted run's hold its plates and fragments (tests/test_vtk.py's checks; the crushing's VTK test was a run
    of its own)."""
    from surfindent.io.readers import read_run

    def script(name):       # each run in a folder of its own, under one name (the VTK files' names come from it)
        out = str(tmp_path / name / "crush.h5")
        return out, ["/usr/bin/python3", os.path.join(ROOT, "scripts", "crushing.py"), "--preset", "small",
                     "--hold-steps", "2000", "--out", out, "--checkpoint-every", str(CHECKPOINT_EVERY), "--quiet",
                     "--vtk", str(tmp_path / name / "vtk"), "--vtk-every", "5000"]
    env = dict(os.environ, YADE_PREFIX=PREFIX, OMP_NUM_THREADS="1")
    out, args = script("whole")
    subprocess.run(args, env=env, check=True, capture_output=True, timeout=900)
    cut_out, cut_args = script("cut")
    cut = subprocess.run(cut_args, env=dict(env, **{KILL_AFTER_CHECKPOINT: "2"}), capture_output=True, timeout=900)
    assert cut.returncode == -signal.SIGKILL, cut.stderr
    assert checkpoint_step(cut_out[:-3] + ".ckpt") == 2 * CHECKPOINT_EVERY
    done = subprocess.run(cut_args, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    assert f"resuming from the checkpoint at step {2 * CHECKPOINT_EVERY}" in done.stdout
    whole, again = read_run(out), read_run(cut_out)
    assert 0 < whole["n_breaks"][np.searchsorted(whole["iteration"], 2 * CHECKPOINT_EVERY)] < whole["scalars"]["events"]
    for name in ("gap", "load_top", "n_fragments", "n_breaks", "iv_bottom"):
        np.testing.assert_array_equal(whole[name], again[name], err_msg=name)
    for name in ("fragments", "events", "d50", "cluster_after_unload_share", "energy_residual_share"):
        assert again["scalars"][name] == whole["scalars"][name], name
    files = {name: sorted(os.listdir(tmp_path / name / "vtk")) for name in ("whole", "cut")}
    assert files["whole"] == files["cut"] and len(files["whole"]) > 3 * 2 * CHECKPOINT_EVERY // 5000
    for f in files["whole"]:
        assert (tmp_path / "whole" / "vtk" / f).read_bytes() == (tmp_path / "cut" / "vtk" / f).read_bytes(), f
    from test_vtk import check_crushing_files       # skips here without Debian's python3-vtk9
    check_crushing_files(tmp_path / "whole" / "vtk", out)


@pytest.mark.slow
def test_a_sheared_agglomerate_counts_the_grain_bonds_the_shear_breaks(agglomerate_run):
    """Sheared from the crushing's final state (0.6 mm of slip at 900 MPa), the plates break grain bonds; the shear's
    breaks are those bonds, counted again by hand in the scene (a bond is intact while its contact is real, bonded
    and of the grain bond's strength), less the crushing's (before: the breakage events, none); its fragments are the
    clusters the intact bonds hold (here the shear breaks the crushing's last intact bonds: one sphere a fragment)."""
    from yade import O
    from surfindent.models import clusters
    from surfindent.scenarios import shearing
    scene, crushed, _ = agglomerate_run
    run = shearing.Shearing(shearing.ShearInputs(crushing.CrushingInputs(**SMALL)), scene["final"]).run()
    m = run.measures()
    bonds = run.crushing.sc.grain_bonds
    intact = []
    for (a, b), strength in zip(bonds.pairs.tolist(), bonds.strengths):
        try:
            i = O.interactions[a, b]
        except IndexError:
            i = None
        intact.append(i is not None and i.isReal and i.phys.bonded and i.phys.normalStrength == strength)
    intact = np.array(intact)
    assert m.breaks_during_shear == len(bonds.pairs) - intact.sum() - crushed.scalars["events"] > 0
    index = {b: k for k, b in enumerate(scene["ids"])}
    kept = np.array([(index[a], index[b]) for a, b in bonds.pairs[intact]], dtype=int).reshape(-1, 2)
    fragments = clusters.cluster_labels(len(scene["ids"]), kept).max() + 1
    run.crushing.sc.grain_bonds.update()
    assert run.n_fragments() == fragments


def test_the_small_preset_makes_an_agglomerate_a_small_grain_and_leaves_a_sphere_grain_the_sands():
    """The small preset is a smoke test: an agglomerate of the sand's 1.54 mm is 5,371 spheres (hours), so the small
    preset's agglomerate is a 0.4 mm grain (64 spheres of 80 um, a minute); a sphere grain keeps the sand's size (its
    three breaks), the full preset the sand's for both, and a given diameter wins. The unloading lift is the
    preset's (the full 0.5 mm would take the 0.4 mm grain's smoke test longer than its crushing) unless given."""
    assert crushing.CrushingInputs(preset="small").lift == 0.05e-3 and crushing.CrushingInputs().lift == 0.5e-3
    assert crushing.CrushingInputs(preset="small", unload_lift=0.2e-3).lift == 0.2e-3
    assert crushing.CrushingInputs(preset="small", grain="agglomerate").diameter == 0.4e-3
    assert crushing.CrushingInputs(preset="small", grain="sphere").diameter == 1.54e-3
    assert crushing.CrushingInputs(grain="agglomerate", sand="AT").diameter == 1.25e-3
    assert crushing.CrushingInputs(preset="small", grain="agglomerate", grain_diameter=0.8e-3).diameter == 0.8e-3
