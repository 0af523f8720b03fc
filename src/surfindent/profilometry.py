"""Measured indents: optical-profilometer point clouds and summarised measurements (spec section 7).

Units: SI inside (metres, newtons); files state theirs (point clouds: the ``unit`` argument;
measurement CSV: N and mm). Sign convention: z points out of the specimen (up), so an indent
is a depression with negative levelled z, and ``depth`` is a positive number.

Point clouds are text rows ``x y z`` (whitespace, comma or semicolon separated), as in the
public R260 data set (Zenodo 10.5281/zenodo.13359283), which is not reachable from here:
the code is tested on ``synthetic_cloud`` data, labelled SYNTHETIC wherever it is written.

``analyse_indent`` levels, centres and measures one indent:
  plane     least-squares plane z = c + sx x + sy y, first through the border frame of the
            field, then (iterated) through the reference area, with clipping of residuals
            beyond 4 RMS (dust, spikes); levelled height zl = z - plane
  reference the points farther than ``exclusion_factor`` * D/2 from the indent centre
  centre    vertex of the paraboloid of revolution zl = zb + rho²/(2 Rc) fitted by least
            squares to the points within ``fit_fraction`` * D/2 of the centre (iterated; the
            first guess from a coarse cell-averaged height map)
  depth     -min(zl) over the points within ``near_radius`` (horizontal distance) of the
            centre: the paper's "minimum z near the centre". With roughness this exceeds the
            bottom depth: for n points with independent Gaussian heights of RMS s it is
            biased by about s * E[max of n standard normals] (2.1 s for n = 35)
  depth_fit -zb of the paraboloid: the bottom depth without that noise bias
  diameter  2 r_k: r_k is the first radius beyond the deepest point of the azimuthally
            averaged profile at which that profile rises to -k_rim * Rq (linear
            interpolation between radial bins). For a spherical cap of depth h on a sphere of
            radius R: D = 2 sqrt(2 R h' - h'²), h' = h - k_rim Rq (k_rim * Rq must be well
            above 0: see ``analyse_indent``)
  rq        RMS of zl over the reference area (areal Sq; no waviness filter), without the
            outliers the plane fit left out (beyond 4 RMS, iterated)
"""
import csv
import math
import re
from dataclasses import dataclass

import numpy as np

UNITS = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "µm": 1e-6}
BALL_RADIUS = 8.73e-3 / 2       # AISI 440C ball of the experiment [m]
FIELD_SIZE = 3.66e-3            # side of the scanned square [m]
_SPLIT = re.compile(r"[,;\s]+")
_UNITS_LINE = re.compile(r"^#\s*units:\s*(\S+)", re.IGNORECASE)


def _scale(unit):
    """Metres per file unit."""
    if unit not in UNITS:
        raise ValueError(f"unknown unit {unit!r}: use one of 'um', 'mm', 'm'")
    return UNITS[unit]


# ---------------------------------------------------------------- point-cloud files

def read_point_cloud(path, unit="mm"):
    """Read a point cloud (rows ``x y z`` in ``unit``: 'um', 'mm' or 'm') -> x, y, z [m].

    Lines starting with '#' and blank lines are skipped anywhere; lines that are not three
    numbers are taken as a header only before the first data row and are an error after it.
    A '# units: <u>' line (as ``write_point_cloud`` writes) that disagrees with ``unit`` is an
    error. ValueError for: no data rows, a row without exactly 3 values, non-numeric or
    non-finite values.
    """
    scale = _scale(unit)
    rows = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for lineno, line in enumerate(f, 1):
            text = line.strip()
            if not text:
                continue
            if text.startswith("#"):
                m = _UNITS_LINE.match(text)
                if m and m.group(1) != unit and UNITS.get(m.group(1)) != scale:
                    raise ValueError(f"{path}: file says units {m.group(1)!r}, unit={unit!r} was given")
                continue
            parts = [p for p in _SPLIT.split(text) if p]
            try:
                values = [float(p) for p in parts]
            except ValueError:
                if not rows:
                    continue            # header line
                raise ValueError(f"{path}:{lineno}: not a number in {text!r}") from None
            if len(values) != 3:
                raise ValueError(f"{path}:{lineno}: expected 3 columns (x y z), found {len(values)}")
            if not all(math.isfinite(v) for v in values):
                raise ValueError(f"{path}:{lineno}: non-finite value in {text!r}")
            rows.append(values)
    if not rows:
        raise ValueError(f"{path}: no data rows (x y z)")
    data = np.asarray(rows) * scale
    return data[:, 0].copy(), data[:, 1].copy(), data[:, 2].copy()


def write_point_cloud(path, x, y, z, unit="mm", header=None):
    """Write rows ``x y z`` (given in metres) in ``unit``, 10 significant digits.

    header: a string or list of strings, each written as a '# ' comment line; then a
    '# units: <unit> (columns x y z)' line, which ``read_point_cloud`` checks.
    """
    scale = _scale(unit)
    x, y, z = (np.asarray(a, dtype=float).ravel() for a in (x, y, z))
    if not (len(x) == len(y) == len(z)):
        raise ValueError("x, y, z must have the same length")
    lines = [header] if isinstance(header, str) else list(header or [])
    with open(path, "w", encoding="utf-8") as f:
        for line in lines:
            f.write(f"# {line}\n")
        f.write(f"# units: {unit} (columns x y z)\n")
        np.savetxt(f, np.column_stack([x, y, z]) / scale, fmt="%.10g")


# ---------------------------------------------------------------- synthetic data

@dataclass
class SyntheticCloud:
    """A SYNTHETIC point cloud (not measured) and the truth it was made from.

    x, y, z [m]; depth h and diameter d = 2 sqrt(2 R h - h²) of the spherical cap [m];
    ball_radius R [m]; centre (x, y) [m]; tilt (dz/dx, dz/dy) [-]; offset [m];
    roughness_rq: RMS of the added Gaussian heights [m]; spacing [m]; seed.
    """
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    depth: float
    ball_radius: float
    diameter: float
    centre: tuple
    tilt: tuple
    offset: float
    roughness_rq: float
    spacing: float
    seed: int

    @property
    def header(self):
        """The '# SYNTHETIC ...' comment for ``write_point_cloud``."""
        return (f"SYNTHETIC point cloud from surfindent.profilometry.synthetic_cloud, not measured: "
                f"spherical-cap indent depth {self.depth * 1e3:.6g} mm, ball radius "
                f"{self.ball_radius * 1e3:.6g} mm, diameter {self.diameter * 1e3:.6g} mm, centre "
                f"({self.centre[0] * 1e3:.6g}, {self.centre[1] * 1e3:.6g}) mm, tilt {self.tilt}, "
                f"offset {self.offset * 1e3:.6g} mm, roughness Rq {self.roughness_rq * 1e3:.6g} mm, "
                f"spacing {self.spacing * 1e3:.6g} mm, seed {self.seed}")


def synthetic_cloud(depth, ball_radius=None, diameter=None, size=FIELD_SIZE, spacing=15e-6,
                    tilt=(0.0, 0.0), offset=0.0, roughness_rq=3e-6, centre=None, z_step=0.0, seed=0):
    """SYNTHETIC profilometer scan of a spherical-cap indent (for tests; not measured data).

    A square grid x, y in [0, size] [m] with the given spacing [m] (default 15 µm: 245² =
    60,025 points on 3.66 mm) and heights [m]
        z = offset + tilt[0] x + tilt[1] y + cap(rho) + noise,
        cap = -h + R - sqrt(R² - rho²) for rho < d/2, else 0,   rho = |(x, y) - centre|,
    i.e. the cap of a ball of radius R pressed to depth h, d = 2 sqrt(2 R h - h²); the tilt
    (slopes, dimensionless) is added, not rotated (exact for the analysis, which subtracts a
    plane). Give ball_radius R, or the diameter d (then R = (d²/4 + h²)/(2 h)); default
    R = 4.365 mm. centre defaults to the middle of the field. noise: independent Gaussian,
    RMS roughness_rq [m], from numpy's default_rng(seed); z_step > 0 rounds z to that
    resolution [m] (the profilometer's is 500 nm).
    """
    if ball_radius is not None and diameter is not None:
        raise ValueError("give ball_radius or diameter, not both")
    if not depth > 0:
        raise ValueError("depth must be > 0")
    if diameter is not None:
        ball_radius = (diameter**2 / 4 + depth**2) / (2 * depth)
    ball_radius = BALL_RADIUS if ball_radius is None else float(ball_radius)
    if not depth <= ball_radius:
        raise ValueError("depth must not exceed the ball radius")
    if not (spacing > 0 and size > spacing):
        raise ValueError("need 0 < spacing < size")
    cap_diameter = 2 * math.sqrt(2 * ball_radius * depth - depth**2)
    cx, cy = (size / 2, size / 2) if centre is None else centre
    n = int(round(size / spacing)) + 1
    g = np.arange(n) * spacing
    x, y = (a.ravel() for a in np.meshgrid(g, g, indexing="ij"))
    rho2 = (x - cx)**2 + (y - cy)**2
    cap = np.where(rho2 < cap_diameter**2 / 4,
                   -depth + ball_radius - np.sqrt(np.maximum(ball_radius**2 - rho2, 0.0)), 0.0)
    z = offset + tilt[0] * x + tilt[1] * y + cap
    z = z + np.random.default_rng(seed).normal(0.0, roughness_rq, z.shape)
    if z_step > 0:
        z = np.round(z / z_step) * z_step
    return SyntheticCloud(x, y, z, float(depth), ball_radius, cap_diameter, (cx, cy),
                          (float(tilt[0]), float(tilt[1])), float(offset), float(roughness_rq),
                          float(spacing), seed)


# ---------------------------------------------------------------- indent analysis

@dataclass
class IndentMeasurement:
    """One analysed indent (definitions: module docstring). Lengths in metres.

    depth: -min levelled z within near_radius of the centre; depth_fit: depth of the fitted
    paraboloid's vertex; diameter: 2 r at which the averaged profile reaches -k_rim*rq;
    rq: RMS levelled height of the reference area (outliers beyond 4 RMS left out); centre (x, y); cap_radius: curvature
    radius Rc of the paraboloid; tilt (dz/dx, dz/dy) and offset (z at x = y = 0) of the
    reference plane; profile_r, profile_z: azimuthally averaged levelled profile (bin mean
    radius, bin mean zl); n_points: points analysed; n_reference: points in the reference area.
    """
    depth: float
    depth_fit: float
    diameter: float
    rq: float
    centre: tuple
    cap_radius: float
    tilt: tuple
    offset: float
    near_radius: float
    k_rim: float
    n_points: int
    n_reference: int
    profile_r: np.ndarray
    profile_z: np.ndarray


def _fit_plane(x, y, z, clip=4.0, n_iter=3):
    """Least-squares plane z = c + sx x + sy y, refitted n_iter times without the points whose
    |residual| exceeds clip x RMS residual. Returns (c, sx, sy) and the mask of points kept."""
    x0, y0 = x.mean(), y.mean()
    keep = np.ones(len(x), bool)
    for it in range(n_iter + 1):
        a = np.column_stack([np.ones(keep.sum()), x[keep] - x0, y[keep] - y0])
        (c, sx, sy), *_ = np.linalg.lstsq(a, z[keep], rcond=None)
        res = z - (c + sx * (x - x0) + sy * (y - y0))
        rms = math.sqrt(np.mean(res[keep]**2))
        new = np.abs(res) <= clip * rms
        if it == n_iter or rms == 0 or np.array_equal(new, keep) or new.sum() < 3:
            break
        keep = new
    return (c - sx * x0 - sy * y0, sx, sy), keep


def _first_guess(x, y, zl, n_cells=24, detect_factor=5.0):
    """Centre and radius of the region below half the depth, from the mean zl on an
    n_cells x n_cells map; ValueError if no cell lies detect_factor noise levels (MAD of
    the cell means) below the typical one."""
    xmin, ymin = x.min(), y.min()
    wx, wy = (x.max() - xmin) / n_cells, (y.max() - ymin) / n_cells
    ix = np.minimum(((x - xmin) / wx).astype(int), n_cells - 1)
    iy = np.minimum(((y - ymin) / wy).astype(int), n_cells - 1)
    cell = ix * n_cells + iy
    count = np.bincount(cell, minlength=n_cells**2)
    mean = np.bincount(cell, zl, minlength=n_cells**2) / np.maximum(count, 1)
    valid = count >= 3
    typical = np.median(mean[valid])
    noise = 1.4826 * np.median(np.abs(mean[valid] - typical))
    lowest = mean[valid].min() - typical
    if not (lowest < 0 and lowest < -detect_factor * noise):
        raise ValueError("no indent found: no part of the surface lies clearly below the rest "
                         f"(deepest {n_cells}x{n_cells} cell mean {-lowest:.3g} m below typical, "
                         f"cell noise {noise:.3g} m)")
    low = valid & (mean - typical < 0.5 * lowest)
    sel = low[cell]
    radius = math.sqrt(low.sum() * wx * wy / math.pi)
    return (x[sel].mean(), y[sel].mean()), max(radius, 1.5 * max(wx, wy))


def _fit_paraboloid(x, y, zl, centre, radius):
    """Paraboloid of revolution zl = zb + rho²/(2 Rc) about a free vertical axis, least
    squares over the points within ``radius`` of ``centre``. Returns (xc, yc), zb, Rc."""
    sel = (x - centre[0])**2 + (y - centre[1])**2 < radius**2
    if sel.sum() < 10:
        raise ValueError(f"too few points ({sel.sum()}) to fit the indent bottom")
    u, v = x[sel] - centre[0], y[sel] - centre[1]
    a = np.column_stack([np.ones_like(u), u, v, u**2 + v**2])
    norm = np.abs(a).max(axis=0)
    coef, *_ = np.linalg.lstsq(a / norm, zl[sel], rcond=None)
    c0, cu, cv, cq = coef / norm
    if not cq > 0:
        raise ValueError("the indent bottom is not concave upwards: not an indent")
    uc, vc = -cu / (2 * cq), -cv / (2 * cq)
    return (centre[0] + uc, centre[1] + vc), c0 - cq * (uc**2 + vc**2), 1 / (2 * cq)


def _profile(x, y, zl, centre, bin_width):
    """Azimuthally averaged profile: (mean radius, mean zl) of the points in each ring of
    width bin_width about centre (rings with fewer than 3 points left out)."""
    rho = np.hypot(x - centre[0], y - centre[1])
    ring = (rho / bin_width).astype(int)
    count = np.bincount(ring)
    ok = count >= 3
    r = np.bincount(ring, rho)[ok] / count[ok]
    return r, np.bincount(ring, zl)[ok] / count[ok]


def _rim_radius(r, zbar, level):
    """First radius beyond the profile's minimum where zbar >= level (linear interpolation;
    level lowered by 1e-9 of the depth against rounding errors on noise-free data)."""
    i0 = int(np.argmin(zbar))
    above = np.nonzero(zbar[i0:] >= level + 1e-9 * zbar[i0])[0]
    if len(above) == 0:
        raise ValueError("the indent profile does not return to the reference level inside the field")
    i = i0 + above[0]
    if i == 0:
        return r[0]
    return r[i - 1] + (level - zbar[i - 1]) * (r[i] - r[i - 1]) / (zbar[i] - zbar[i - 1])


def analyse_indent(x, y, z, rim_fraction=0.1, exclusion_factor=1.5, k_rim=1.0, near_radius=50e-6,
                   fit_fraction=0.7, bin_width=None, n_iter=3):
    """Level, centre and measure one indent in a point cloud x, y, z [m] -> IndentMeasurement.

    Definitions: module docstring. Steps: (1) plane through the border frame of width
    rim_fraction x the shorter side of the bounding box; (2) n_iter times: first guess of the
    centre (coarse height map), paraboloid fit within fit_fraction x D/2 (first time: within
    the region below half the depth), profile and diameter D, plane refitted through the
    points beyond exclusion_factor x D/2 (pile-up beside the indent is excluded that way);
    (3) the same measurement on the final levelling, depth and Rq. bin_width of the radial
    profile [m]: default the mean point spacing sqrt(area/N) (wider bins blur the kink at the
    rim and overestimate D; narrower ones are noisier). Keep k_rim * Rq well above zero: at
    level 0 the profile only touches the reference at the rim, and the crossing is found in
    the first ring wholly outside the cap (D too large by up to ~1.5 bin widths). Tilts of a
    few degrees and any offset are removed by the plane. ValueError if no indent stands out:
    no cell of a 24 x 24 map of mean heights lies 5 noise levels (MAD of the cell means)
    below the typical cell (a 5 µm deep cap under 2.8 µm roughness is still found).
    """
    x, y, z = (np.asarray(a, dtype=float).ravel() for a in (x, y, z))
    if not (len(x) == len(y) == len(z)):
        raise ValueError("x, y, z must have the same length")
    if len(x) < 100:
        raise ValueError(f"too few points ({len(x)}) for an indent analysis")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise ValueError("x, y, z must be finite")
    lx, ly = np.ptp(x), np.ptp(y)
    if bin_width is None:
        bin_width = math.sqrt(lx * ly / len(x))
    band = rim_fraction * min(lx, ly)
    border = np.minimum.reduce([x - x.min(), x.max() - x, y - y.min(), y.max() - y]) < band
    plane, kept = _fit_plane(x[border], y[border], z[border])
    ref = border
    for it in range(n_iter + 1):
        zl = z - (plane[0] + plane[1] * x + plane[2] * y)
        rq = math.sqrt(np.mean(zl[ref][kept]**2))
        if it == 0:
            centre, radius = _first_guess(x, y, zl)
        else:
            radius = fit_fraction * diameter / 2
        for _ in range(2):              # refit about the fitted centre
            centre, zb, rc = _fit_paraboloid(x, y, zl, centre, radius)
        r, zbar = _profile(x, y, zl, centre, bin_width)
        diameter = 2 * _rim_radius(r, zbar, -k_rim * rq)
        if it == n_iter:
            break
        ref = np.hypot(x - centre[0], y - centre[1]) > exclusion_factor * diameter / 2
        if ref.sum() < max(100, 0.05 * len(x)):
            raise ValueError(f"too few points ({ref.sum()}) outside {exclusion_factor} x the indent "
                             "radius to level the surface: scan a larger field")
        plane, kept = _fit_plane(x[ref], y[ref], z[ref])
    near = np.hypot(x - centre[0], y - centre[1]) <= near_radius
    if not near.any():
        raise ValueError(f"no point within near_radius = {near_radius} m of the indent centre")
    return IndentMeasurement(depth=float(-zl[near].min()), depth_fit=float(-zb), diameter=float(diameter),
                             rq=rq, centre=(float(centre[0]), float(centre[1])), cap_radius=float(rc),
                             tilt=(float(plane[1]), float(plane[2])), offset=float(plane[0]),
                             near_radius=near_radius, k_rim=k_rim, n_points=len(x),
                             n_reference=int(ref.sum()), profile_r=r, profile_z=zbar)


# ---------------------------------------------------------------- summarised measurements

COLUMNS = ("load_N", "depth_mm", "diameter_mm", "repetition")


@dataclass
class Measurement:
    """One indentation measurement: load [N], depth [m], diameter [m] (NaN: not measured),
    repetition number, source (e.g. 'synthetic' or the point-cloud file name)."""
    load: float
    depth: float
    diameter: float
    repetition: int
    source: str = ""


def write_measurements_csv(path, rows, header=None):
    """Write Measurements to CSV with columns load_N, depth_mm, diameter_mm, repetition,
    source (NaN written as an empty cell). header: comment line(s) written first as '# ...'
    (e.g. 'SYNTHETIC ...')."""
    lines = [header] if isinstance(header, str) else list(header or [])

    def num(v, scale):
        return "" if math.isnan(v) else f"{v * scale:.10g}"

    with open(path, "w", newline="", encoding="utf-8") as f:
        for line in lines:
            f.write(f"# {line}\n")
        w = csv.writer(f)
        w.writerow(COLUMNS + ("source",))
        for m in rows:
            w.writerow([num(m.load, 1.0), num(m.depth, 1e3), num(m.diameter, 1e3), int(m.repetition), m.source])


def read_measurements_csv(path):
    """Read a measurement CSV -> list of Measurement (SI). Columns load_N, depth_mm,
    diameter_mm, repetition are required, source optional, others ignored; lines starting
    with '#' are skipped. An empty depth or diameter cell means 'not measured' (NaN).
    ValueError on missing columns, non-numeric or non-finite numbers, load <= 0, negative
    depth/diameter, non-integer repetition, or no rows."""
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(line for line in f if not line.lstrip().startswith("#"))
        names = [n.strip() for n in (reader.fieldnames or [])]
        missing = [c for c in COLUMNS if c not in names]
        if missing:
            raise ValueError(f"{path}: missing column(s) {', '.join(missing)} (found {names})")
        reader.fieldnames = names
        out = []
        for row in reader:
            line = reader.line_num
            if not any((v or "").strip() for v in row.values() if isinstance(v, str)):
                continue

            def number(col, optional=False):
                text = (row.get(col) or "").strip()
                if optional and text == "":
                    return math.nan
                try:
                    v = float(text)
                except ValueError:
                    raise ValueError(f"{path}:{line}: {col} {text!r} is not a number") from None
                if not math.isfinite(v) or v < 0:
                    raise ValueError(f"{path}:{line}: {col} must be finite and >= 0, got {text!r}")
                return v

            load = number("load_N")
            if load == 0:
                raise ValueError(f"{path}:{line}: load_N must be > 0")
            rep_text = (row.get("repetition") or "").strip()
            try:
                rep = int(rep_text)
            except ValueError:
                raise ValueError(f"{path}:{line}: repetition {rep_text!r} is not an integer") from None
            out.append(Measurement(load, number("depth_mm", True) * 1e-3, number("diameter_mm", True) * 1e-3,
                                   rep, (row.get("source") or "").strip()))
    if not out:
        raise ValueError(f"{path}: no measurement rows")
    return out
