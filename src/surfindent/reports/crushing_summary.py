"""The summary of the crushing runs: one HDF5 file with every run, and the CSV of the paper's measures.

:func:`summarize` reads the complete crushing run files of any folder (naming each file left out: not complete, another
scenario's) and writes into a results folder ``crushing_summary.h5`` (per run: the records, both plates' depth maps, the
fragments, the breakage events, the overlap ratios, inputs, measures, versions: what Fig. 14 needs) and
``crushing_runs.csv``, one row per run with the columns :data:`COLUMNS` (units in the names; hardness empty for rigid
plates; force_kN the top plate's load at the end, plate_contact_load_share its share carried by plate-plate contacts,
solid_volume_ratio the fragments' summed volume over the grain's, d50 by mass; seed and run, the seed of the strengths
and the run's name, beyond the issue's columns, so that repeats with other strengths are told apart; grain, the grain's
representation, so that the runs of the earlier model, one sphere that splits, are told from the agglomerates' and a
sweep's time estimate, :mod:`surfindent.sweeps.estimates`, does not take one for the other; the unloaded second-heaviest
cluster's mass share and the number of clusters of at least 5 % of the mass, one large cluster or several smaller ones;
the preset, the load factor, the plate size (empty at the preset's), the sand-sand law, the split and the grain diameter
(empty at the sand's), the inputs a sweep's rows vary, so that its estimate takes a run of the same kind). Runs already
in the summary are kept."""
import json
import os
from typing import Optional

import numpy as np

from ..io.hdf5 import new_file, versions
from ..io.readers import read_crushing_summary
from ..io.tables import write_csv
from ..scenarios.crushing_scene import inputs_from_dict
from .run_files import complete_runs, no_runs

SUMMARY = "crushing_summary.h5"
COLUMNS = ("sand", "plates", "hardness_GPa", "wet", "load_on", "force_kN", "max_depth_mm", "iv_bottom_mm3",
           "cluster_length_mm", "plates_touch", "plate_contact_load_share", "overlap_ratio_p80", "fragments",
           "solid_volume_ratio", "d50_um", "wall_time_s", "seed", "run", "energy_residual_share",
           "onset_share_below_limit", "onset_force_kN", "spread_r90_mm", "off_plates_mass_share",
           "cluster_after_unload_share", "cluster_solid_fraction", "d10_um", "d90_um", "grain",
           "second_cluster_after_unload_share", "large_clusters_after_unload", "preset", "load_factor",
           "plate_size_mm", "sand_law", "split", "grain_diameter_mm")


TEXT_GROUPS = ("inputs", "scalars", "versions", "input_units")


def _jsonable(d):
    return {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in d.items()}


def _write_group(g, content):
    for k, v in content.items():
        if isinstance(v, dict):
            _write_group(g.create_group(k), v)
        else:
            g.create_dataset(k, data=np.asarray(v))


def summarize(runs_dir: str, out_dir: str) -> tuple:
    """Merge the complete crushing run files of ``runs_dir`` into the summary and the CSV in ``out_dir``: ``(runs,
    notes)``, run name -> run and one line per file left out. Raises UserError if there is no run at all."""
    path = os.path.join(out_dir, SUMMARY)
    runs = read_crushing_summary(path)
    found, notes = complete_runs(runs_dir, _crushing_run, skip=(SUMMARY,))
    for full, run in found:
        runs[os.path.splitext(os.path.basename(full))[0]] = run
    if not runs:
        raise no_runs("crushing runs", runs_dir, notes)
    with new_file(path) as f:
        top = f.create_group("runs")
        for name, run in sorted(runs.items()):
            g = top.create_group(name)
            _write_group(g, {k: v for k, v in run.items() if k not in TEXT_GROUPS})
            for key in TEXT_GROUPS:       # text: attributes as JSON
                if key in run:
                    g.attrs[key] = json.dumps(_jsonable(run[key]), default=str)
        f.attrs["units"] = "SI: m, N, m^3, s"
        f.attrs["versions"] = json.dumps(versions())
    write_csv(os.path.join(out_dir, "crushing_runs.csv"), COLUMNS, [table_row(n, r) for n, r in sorted(runs.items())])
    return runs, notes


def _crushing_run(path: str, run: dict) -> Optional[str]:
    """None for a crushing run file, else why not (for :func:`~surfindent.reports.run_files.complete_runs`)."""
    try:
        inputs_from_dict(run["inputs"])
    except ValueError as e:
        return f"not a crushing run ({e})"
    return None if "fragments" in run else "not a crushing run (no fragments)"


def table_row(name: str, run: dict) -> dict:
    """The CSV row of a run: :data:`COLUMNS`, as text."""
    inp, s = inputs_from_dict(run["inputs"]), run["scalars"]
    hardness = "" if inp.plates == "rigid" else f"{inp.hardness / 1e9:g}"
    return dict(sand=inp.sand, plates=inp.plates, hardness_GPa=hardness, wet=inp.wet, load_on=inp.load_on,
                force_kN=f"{run['load_top'][-1] / 1e3:.4g}",
                max_depth_mm=f"{max(s['max_depth_bottom'], s['max_depth_top']) * 1e3:.5f}",
                iv_bottom_mm3=f"{s['iv_bottom'] * 1e9:.5g}", cluster_length_mm=f"{s['cluster_length'] * 1e3:.4f}",
                plates_touch=bool(s["plates_touch"]),
                plate_contact_load_share=f"{s.get('plate_contact_load_share', 0.0):.4f}",
                overlap_ratio_p80=f"{s['overlap_ratio_p80']:.4f}", fragments=int(s["fragments"]),
                solid_volume_ratio=f"{s['solid_volume_ratio']:.4f}" if "solid_volume_ratio" in s else "",
                d50_um=f"{s['d50'] * 1e6:.1f}" if "d50" in s else "", wall_time_s=f"{s['wall_time_s']:.0f}",
                seed=inp.seed, run=name, grain=inp.grain, preset=inp.preset, load_factor=f"{inp.load_factor:g}",
                plate_size_mm=_mm(inp.plate_size), sand_law=inp.sand_law,
                split=inp.split, grain_diameter_mm=_mm(inp.grain_diameter), **_newer(s))


def _mm(length: Optional[float]) -> str:
    """An input length [m] in mm as text, empty for None (the default worked out from other inputs)."""
    return "" if length is None else f"{length * 1e3:g}"


def _newer(s: dict) -> dict:
    """The columns of the measures runs made before them do not have (empty there)."""
    def text(name, scale, fmt):
        return format(s[name] * scale, fmt) if name in s else ""
    return dict(energy_residual_share=text("energy_residual_share", 1, ".4f"),
                onset_share_below_limit=text("onset_share_below_limit", 1, ".4f"),
                onset_force_kN=text("onset_load", 1e-3, ".4g"), spread_r90_mm=text("spread_r90", 1e3, ".4f"),
                off_plates_mass_share=text("off_plates_mass_share", 1, ".4f"),
                cluster_after_unload_share=text("cluster_after_unload_share", 1, ".4f"),
                cluster_solid_fraction=text("cluster_solid_fraction", 1, ".4f"),
                d10_um=text("d10", 1e6, ".1f"), d90_um=text("d90", 1e6, ".1f"),
                second_cluster_after_unload_share=text("second_cluster_after_unload_share", 1, ".4f"),
                large_clusters_after_unload=text("large_clusters_after_unload", 1, ".0f"))
