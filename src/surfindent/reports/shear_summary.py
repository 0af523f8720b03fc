"""The table of the shearing runs: one CSV row per run with the traction and the load shares.

:func:`summarize` reads the complete shearing run files of any folder (naming each file left out: not marked
complete, as a failed or interrupted run's file is not, or another scenario's) and writes ``shear_runs.csv`` with the
columns :data:`COLUMNS` (run the file's name, preset the crushing's, ``small`` a smoke test; sand empty for the
unsanded reference; hardness empty for rigid plates; traction_peak the largest mean over one grid period of slip,
traction_steady the mean over whole grid periods in the last half of the slip; sand_steel_normal_share the share of
the normal load through sand-steel contacts there; slip_mm the slip reached; breaks_during_shear the breakage events
during the slip; rolling_resistance the sand-steel contacts' eta, 0 for none, the default, and for runs made before
the option; slip_speed_m_s the top plate's speed [m/s], crushing_seed the seed of the crushing it starts from: the
columns beyond the issue's, so that the rows of the option, of the slip speed's lever and of a repeat with other
strengths are told apart; crushing_rolling_resistance the eta the crushed state's own contacts carry into the
shearing, free_rolling whether the shearing set it to 0 in every contact). :func:`traction_per_period` gives a run's
mean traction over each grid period of its slip."""
import os
from typing import Optional

from ..io.tables import write_csv
from ..scenarios.shearing import inputs_from_flat, period_means
from .run_files import complete_runs, no_runs

TABLE = "shear_runs.csv"
COLUMNS = ("run", "preset", "sand", "hardness_GPa", "wet", "rule", "mu_sand_steel", "mu_steel_steel",
           "traction_peak", "traction_steady", "sand_steel_normal_share", "plates_touch", "slip_mm",
           "breaks_during_shear", "wall_time_s", "rolling_resistance", "slip_speed_m_s", "crushing_seed",
           "crushing_rolling_resistance", "free_rolling")


def _shearing_run(path: str, run: dict) -> Optional[str]:
    """None for a shearing run file, else why not (for :func:`~surfindent.reports.run_files.complete_runs`)."""
    return None if "slip_speed" in run["inputs"] and "traction" in run else "not a shearing run"


def read_runs(runs_dir: str) -> tuple:
    """The complete shearing run files of a folder: ``(runs, notes)``, run name -> run
    (:func:`~surfindent.io.readers.read_run`) in name order, and one line per file left out. Raises UserError if there
    is none."""
    found, notes = complete_runs(runs_dir, _shearing_run)
    if not found:
        raise no_runs("shearing runs", runs_dir, notes)
    return {os.path.splitext(os.path.basename(path))[0]: run for path, run in found}, notes


def summarize(runs_dir: str, out_dir: str) -> tuple:
    """Write the CSV of the complete runs of ``runs_dir`` into ``out_dir``: ``(runs, notes)`` as :func:`read_runs`
    (UserError if there is none)."""
    runs, notes = read_runs(runs_dir)
    write_table(runs, out_dir)
    return runs, notes


def write_table(runs: dict, out_dir: str) -> None:
    """Write ``shear_runs.csv`` of ``runs`` (run name -> run, :func:`read_runs`) into ``out_dir``."""
    write_csv(os.path.join(out_dir, TABLE), COLUMNS, [table_row(name, r) for name, r in runs.items()])


def table_row(name: str, run: dict) -> dict:
    """The CSV row of the run ``name``: :data:`COLUMNS`, as text."""
    inp, s = inputs_from_flat(run["inputs"]), run["scalars"]
    c = inp.crushing
    return dict(run=name, preset=c.preset, sand=c.sand if inp.sanded else "",
                hardness_GPa="" if c.plates == "rigid" else f"{c.hardness / 1e9:g}",
                wet=c.wet, rule=inp.rule, mu_sand_steel=f"{inp.mu_sand_steel:g}",
                mu_steel_steel=f"{inp.steel_friction:g}",
                traction_peak=f"{s['traction_peak']:.4f}", traction_steady=f"{s['traction_steady']:.4f}",
                sand_steel_normal_share=f"{s['sand_steel_normal_share']:.4f}", plates_touch=bool(s["plates_touch"]),
                slip_mm=f"{s['slip'] * 1e3:.4f}", breaks_during_shear=int(s["breaks_during_shear"]),
                wall_time_s=f"{s['wall_time_s']:.0f}", rolling_resistance=f"{inp.rolling_resistance:g}",
                slip_speed_m_s=f"{inp.slip_speed:g}", crushing_seed=c.seed,
                crushing_rolling_resistance=f"{c.rolling_resistance:g}" if inp.sanded else "",
                free_rolling=inp.free_rolling)


def grid_period(run: dict) -> float:
    """The period of a run's plates' grid along the slip (its neighbour spacing) [m]."""
    return inputs_from_flat(run["inputs"]).crushing.grid_spec().d


def traction_per_period(run: dict) -> tuple:
    """A run's mean traction over each whole grid period of slip (:func:`~surfindent.scenarios.shearing.period_means`,
    the period from its plates' grid): ``(period [m], means [-])``."""
    period = grid_period(run)
    sliding = run["slip"] > 0
    return period, period_means(run["slip"][sliding], run["traction"][sliding], period)
