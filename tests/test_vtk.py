"""VTK output for ParaView (``--vtk DIR``, ``--vtk-every N``): the files read back with vtk
hold the run's depths, spheres and grains; the periodic writes fall on multiples of N, also
across checkpoints and resumes; writing changes nothing in the run; bad options are
one-line errors.

Tolerances: the ``.vtp`` depth surfaces are float64 and must equal the HDF5 file's values
exactly; the legacy ``.vtk`` sphere files are written by YADE's VTKExporter with ``%g``
(six significant digits), whose rounding is at most 5e-6 of the value: ``rtol=5e-6``.
"""
import json
import locale
import os
import subprocess
import xml.etree.ElementTree as ElementTree

import h5py
import numpy as np
import pytest
from scipy.spatial import ConvexHull

from conftest import PREFIX, ROOT

pytest.importorskip("vtkmodules", reason="Debian's python3-vtk9 is not installed")

from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOLegacy import vtkPolyDataReader  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader  # noqa: E402

G_RTOL = 5e-6      # %g: six significant digits
SCRIPTS = os.path.join(ROOT, "scripts")


def script(name, *args, timeout=600):
    env = dict(os.environ, YADE_PREFIX=PREFIX)
    return subprocess.run([os.path.join(SCRIPTS, name + ".py"), *map(str, args)], capture_output=True, encoding="utf-8",
                          timeout=timeout, env=env, stdin=subprocess.DEVNULL)


LEGACY_ARRAYS = {"radius", "velocity_m_s", "part", "plastic_depth_m", "yielded", "load_N"}


def read_legacy(path):
    """(points (n, 3), {array name: values}) of a legacy polydata file, read as the README
    says (a plain vtkPolyDataReader reads only the first scalar and vector array); the process's locale kept."""
    r = vtkPolyDataReader()
    r.SetFileName(str(path))
    r.ReadAllScalarsOn()
    r.ReadAllVectorsOn()
    kept = locale.setlocale(locale.LC_CTYPE)
    r.Update()
    # the reader sets the process's locale to "C": a later test's subprocess output (UTF-8) then failed to decode
    locale.setlocale(locale.LC_CTYPE, kept)
    poly = r.GetOutput()
    pd = poly.GetPointData()
    arrays = {pd.GetArrayName(k): vtk_to_numpy(pd.GetArray(k)) for k in range(pd.GetNumberOfArrays())}
    return vtk_to_numpy(poly.GetPoints().GetData()), arrays


def read_vtp(path):
    """(points (n, 3), triangles (m, 3), depth_m (n,)) of a depth surface."""
    r = vtkXMLPolyDataReader()
    r.SetFileName(str(path))
    r.Update()
    poly = r.GetOutput()
    cells = poly.GetPolys()
    offsets = vtk_to_numpy(cells.GetOffsetsArray())
    assert np.all(np.diff(offsets) == 3), "only triangles"
    triangles = vtk_to_numpy(cells.GetConnectivityArray()).reshape(-1, 3)
    return (vtk_to_numpy(poly.GetPoints().GetData()), triangles,
            vtk_to_numpy(poly.GetPointData().GetArray("depth_m")))


def collection(path):
    """[(time [s], file name)] of a .pvd or a .vtk.series, in its order."""
    if str(path).endswith(".series"):
        return [(e["time"], e["name"]) for e in json.load(open(path))["files"]]
    return [(float(d.get("timestep")), d.get("file")) for d in ElementTree.parse(path).iter("DataSet")]


def steps_of(entries):
    return [int(name.rsplit("-", 1)[1].split(".")[0]) for _, name in entries]


def check_series(folder, name, plates, expected_steps):
    """Every collection lists the expected steps, in order, at increasing times, and its files exist."""
    series = [f"{name}-spheres.vtk.series"] + [f"{name}-depth{p}.pvd" for p in plates]
    times = None
    for s in series:
        entries = collection(folder / s)
        assert steps_of(entries) == expected_steps, s
        assert all((folder / f).is_file() for _, f in entries), s
        t = [e[0] for e in entries]
        assert t[0] >= 0 and np.all(np.diff(t) > 0), s
        assert times is None or t == times, "the collections share their times"
        times = t


def check_depth_surface(path, x, y, depth):
    """The .vtp equals the HDF5 grid (x, y, depth: exactly); its triangles are the hexagonal
    grid's (all alike: no sliver; a disk by Euler's formula: no hole), every sphere is a vertex, and they
    cover the plate (its convex hull but for a rim of less than a grid spacing)."""
    points, triangles, d = read_vtp(path)
    np.testing.assert_array_equal(points[:, 0], x)
    np.testing.assert_array_equal(points[:, 1], y)
    np.testing.assert_array_equal(d, depth)
    a, b, c = (points[triangles[:, k], :2] for k in range(3))
    areas = 0.5 * np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
    assert areas.min() > 0.9 * np.median(areas) and areas.max() < 1.1 * np.median(areas)
    assert len(np.unique(triangles)) == len(x), "every sphere is a vertex"
    edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    _, uses = np.unique(edges, axis=0, return_counts=True)
    assert uses.max() == 2, "no edge shared by three triangles"
    # Euler's formula for a triangulated disk (no hole, no overlap): T = 2 N - B - 2, B its boundary's edges
    assert len(triangles) == 2 * len(x) - np.sum(uses == 1) - 2
    hull = ConvexHull(points[:, :2])
    spacing = np.sqrt(4 * np.median(areas) / np.sqrt(3))
    assert hull.volume - hull.area * spacing < areas.sum() < hull.volume


@pytest.mark.slow
@pytest.mark.yade
def test_impact_files_hold_the_runs_depths_and_the_indenter_and_change_nothing(tmp_path):
    """A coarse impact (3011 steps), written every 1000 steps: the last files equal the HDF5
    file's grid, the indenter is the last sphere with its radius and rebound velocity, the
    grid spheres yield and carry load while it is in contact; the run without --vtk gives
    the same HDF5 datasets bit for bit."""
    vtk = tmp_path / "vtk"
    out, plain = tmp_path / "impact.h5", tmp_path / "plain.h5"
    done = script("impact", "--vtk", vtk, "--vtk-every", 1000, "--out", out, "--quiet")
    assert done.returncode == 0, done.stderr
    assert "vtk: 5 steps" in done.stdout and "impact-depth.pvd" in done.stdout
    assert script("impact", "--out", plain, "--quiet").returncode == 0
    with h5py.File(out, "r") as f, h5py.File(plain, "r") as g:
        for name in ("force", "displacement", "indentation_volume", "grid/depth"):
            np.testing.assert_array_equal(f[name][()], g[name][()], err_msg=name)
        x, y, depth = f["grid/x"][()], f["grid/y"][()], f["grid/depth"][()]
        steps, rebound = int(f.attrs["steps"]), float(f.attrs["rebound_speed"])
        radius = float(f["inputs"].attrs["indenter_radius"])
    n = len(x)
    check_series(vtk, "impact", [""], [0, 1000, 2000, 3000, steps])
    check_depth_surface(vtk / f"impact-depth-{steps:08d}.vtp", x, y, depth)
    assert depth.max() > 0.3e-3

    points, arrays = read_legacy(vtk / f"impact-spheres-{steps:08d}.vtk")
    assert set(arrays) == LEGACY_ARRAYS
    _, first = read_legacy(vtk / "impact-spheres-00000000.vtk")     # the scene as it starts
    assert first["plastic_depth_m"].max() == 0 and first["velocity_m_s"][n][2] < 0
    assert len(points) == n + 1
    np.testing.assert_array_equal(arrays["part"], [1] * n + [0])
    np.testing.assert_allclose(points[:n, 0], x, rtol=G_RTOL)
    np.testing.assert_allclose(points[:n, 1], y, rtol=G_RTOL)
    np.testing.assert_allclose(arrays["plastic_depth_m"][:n], depth, rtol=G_RTOL, atol=0)
    assert arrays["radius"][n] == pytest.approx(radius, rel=G_RTOL)
    assert np.linalg.norm(arrays["velocity_m_s"][n]) == pytest.approx(rebound, rel=1e-5)
    assert arrays["velocity_m_s"][n][2] > 0, "the indenter moves up at the end"
    assert arrays["plastic_depth_m"][n] == 0 and np.all(np.isin(arrays["yielded"], (0, 1)))

    # in contact, at step 1000: the spheres' file and the depth surface agree, some spheres
    # yield and carry a load of the order of a_s H
    points, mid = read_legacy(vtk / "impact-spheres-00001000.vtk")
    _, _, mid_depth = read_vtp(vtk / "impact-depth-00001000.vtp")
    np.testing.assert_allclose(mid["plastic_depth_m"][:n], mid_depth, rtol=G_RTOL, atol=0)
    assert 0 < mid_depth.max() < depth.max()
    assert mid["yielded"][:n].sum() >= 3 and mid["load_N"][:n].max() > 10
    assert np.linalg.norm(mid["velocity_m_s"][n]) < 20 and mid["velocity_m_s"][n][2] < 0


def check_crushing_files(vtk, out):
    """A crushing's VTK files in folder ``vtk`` (``crush``, written every 5000 steps, here through checkpoints, a kill
    and a resume: tests/test_agglomerate.py) against its HDF5 file ``out``: no write is lost or moved by a checkpoint;
    the last files equal the file's plates and fragments."""
    with h5py.File(out, "r") as f:
        plates = {p: (f[f"{p}/x"][()], f[f"{p}/y"][()], f[f"{p}/depth"][()]) for p in ("bottom", "top")}
        frag = {k: f[f"fragments/{k}"][()] for k in ("position", "radius", "velocity")}
        steps = int(f.attrs["steps"])
    check_series(vtk, "crush", ["-bottom", "-top"], list(range(0, steps, 5000)) + [steps])
    for p, (x, y, depth) in plates.items():
        check_depth_surface(vtk / f"crush-depth-{p}-{steps:08d}.vtp", x, y, depth)
        assert depth.max() > 20e-6, p

    points, arrays = read_legacy(vtk / f"crush-spheres-{steps:08d}.vtk")
    nb, nt, nf = len(plates["bottom"][0]), len(plates["top"][0]), len(frag["radius"])
    with h5py.File(out, "r") as f:
        # the grain's spheres; the fragments are the clusters of them its intact bonds hold (an agglomerate's)
        assert len(np.unique(f["fragments/fragment"][()])) == f.attrs["fragments"] and len(points) == nb + nt + nf
        target = f["inputs"].attrs["target_force"]
    np.testing.assert_array_equal(arrays["part"], [1] * nb + [2] * nt + [0] * nf)
    depth = np.concatenate([plates["bottom"][2], plates["top"][2]])
    np.testing.assert_allclose(arrays["plastic_depth_m"][:nb + nt], depth, rtol=G_RTOL, atol=0)
    np.testing.assert_allclose(points[nb + nt:], frag["position"], rtol=G_RTOL)
    np.testing.assert_allclose(arrays["radius"][nb + nt:], frag["radius"], rtol=G_RTOL)
    np.testing.assert_allclose(arrays["velocity_m_s"][nb + nt:], frag["velocity"], rtol=G_RTOL, atol=0)
    assert np.all(arrays["plastic_depth_m"][nb + nt:] == 0) and np.all(arrays["load_N"][nb + nt:] == 0)
    # held at the target load (900 MPa over the plates): both plates carry it
    for part in (1, 2):
        assert arrays["load_N"][arrays["part"] == part].sum() == pytest.approx(target, rel=0.05), part


@pytest.mark.yade
def test_a_resumed_run_keeps_the_series_and_writes_on_the_same_steps(tmp_path):
    """In-process, a tiny scene: written every 10 steps; saved at step 30 (before that step's
    write, as a checkpoint on a multiple of N) and run on to 45; read back at 30 (as a
    resumed run): the entries of steps 30 and 40 go and come back, written at the same
    steps; read back without a writer, the PyRunner is taken out."""
    from yade import O, utils
    from surfindent.dem import vtk_output
    O.bodies.append([utils.sphere((x * 3e-3, y * 3e-3, 0), 1e-3, fixed=True) for x in range(3) for y in range(3)])
    grain = O.bodies.append(utils.sphere((3e-3, 3e-3, 2.5e-3), 1e-3))
    O.bodies[grain].state.vel = (0, 0, -1.0)
    O.dt = 1e-6
    request = vtk_output.VtkRequest(str(tmp_path), "t", every=10)

    def writer():
        return vtk_output.VtkOutput(request, [vtk_output.Plate("grid", list(range(9)))], lambda: [grain])
    w = writer()
    w.start(resumed=False)
    vtk_output.attach("t_vtk", w)
    O.run(30, True)
    saved = str(tmp_path / "scene.yade.bin")
    O.save(saved)
    O.run(15, True)
    assert steps_of(collection(tmp_path / "t-depth.pvd")) == [0, 10, 20, 30, 40]
    O.load(saved)
    assert O.iter == 30
    w = writer()
    w.start(resumed=True)
    assert not (tmp_path / "t-spheres-00000040.vtk").exists() and not (tmp_path / "t-depth-00000030.vtp").exists()
    vtk_output.attach("t_vtk", w)
    O.run(20, True)
    check_series(tmp_path, "t", [""], [0, 10, 20, 30, 40])
    O.load(saved)
    vtk_output.attach("t_vtk", None)
    assert not [e for e in O.engines if getattr(e, "label", "") == "t_vtk"]
    O.run(20, True)
    check_series(tmp_path, "t", [""], [0, 10, 20, 30, 40])


def assert_one_line_error(p, *words):
    assert p.returncode == 2, p.stdout + p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in p.stderr and "error:" in lines[0], p.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])


def test_bad_vtk_options_are_one_line_errors_before_any_work(tmp_path):
    out = tmp_path / "x.h5"
    for name in ("impact", "compression", "crushing"):
        assert_one_line_error(script(name, "--vtk", tmp_path, "--vtk-every", 0, "--out", out), "--vtk-every", ">= 1")
    assert_one_line_error(script("impact", "--vtk-every", 100, "--out", out), "--vtk-every needs --vtk")
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert_one_line_error(script("impact", "--vtk", blocker, "--out", out), "--vtk", "not a folder")
    (tmp_path / "x-spheres-00000100.vtk").write_text("earlier")
    assert_one_line_error(script("crushing", "--preset", "small", "--vtk", tmp_path, "--out", out),
                          "--vtk", "x-spheres-00000100.vtk", "--force")
    assert not out.exists() and (tmp_path / "x-spheres-00000100.vtk").read_text() == "earlier"
