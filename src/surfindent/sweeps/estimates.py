"""How long a sweep's runs take, from the scenario's own committed runs (for ``--dry-run``).

The committed results hold a table of each scenario's runs with their wall time (``data/results/<scenario>/*_runs.csv``:
``wall_s`` or ``wall_time_s``, one thread). A sweep's row is expected to take the median wall time of the committed runs
that agree with it on every column both have (``rs`` is ``rs_mm`` there, ``hardness`` ``hardness_GPa``, ``slip-speed``
``slip_speed_m_s``, ``plate-size`` ``plate_size_mm``, ``grain-diameter`` ``grain_diameter_mm``; a compression table's
preset is in its file name; a shear table's ``unsanded`` is an empty ``sand``; a crushing's ``dry`` is the opposite of
its table's ``wet``). A row's values are its command line as the scenario's parser reads it (:func:`option_values`), so
an empty cell is the option's default and a row of defaults is estimated from the runs made with the defaults. An option
whose default is worked out later (None in the parser: a shearing's hardness, from its crushing state) matches every
run, but for the columns of :data:`EMPTY_DEFAULT`, which a runs table leaves empty at the default (a crushing's plate
size, the preset's, and grain diameter, the sand's): a row at the default matches only the runs at the default there. A
row none agrees with has no estimate. The times were measured on the project's 2-core machine, with another run beside
them for the long ones."""
import glob
import math
import os
import statistics
from typing import TYPE_CHECKING

from ..io.tables import read_csv
from ..models.inputs import find_quantity
from ..scenarios.calibration import CalibrationInputs
from ..scenarios.compression_scene import CompressionInputs
from ..scenarios.impact import ImpactInputs
from ..scenarios.shearing import ShearInputs
from ..paths import RESULTS

if TYPE_CHECKING:   # for annotations only
    import argparse

COLUMNS = {"rs": "rs_mm", "hardness": "hardness_GPa", "slip-speed": "slip_speed_m_s",   # table -> runs tables
           "plate-size": "plate_size_mm", "grain-diameter": "grain_diameter_mm"}
INVERTED = {"dry": "wet"}           # a switch whose runs table holds its opposite
EMPTY_DEFAULT = ("plate_size_mm", "grain_diameter_mm")   # empty at the option's default (the preset's, the sand's)
START_S = 1.5      # [s] a run process's start (Python, YADE, the scene) and end, not in the runs' wall times
SWEPT_INPUTS = (ImpactInputs, CompressionInputs, CalibrationInputs, ShearInputs)   # the crushing's through the shearing


def _same(a, b):
    a, b = a.strip().lower(), b.strip().lower()
    flags = {"yes": "true", "no": "false"}
    try:
        return math.isclose(float(a), float(b), rel_tol=1e-9)
    except ValueError:
        return flags.get(a, a) == flags.get(b, b)


def committed_runs(scenario: str) -> list:
    """The committed runs of a scenario: each run's columns as text, plus ``preset`` (from the file name, where it has
    one), ``unsanded`` (where there is a ``sand`` column: "yes" where it is empty, a shearing's unsanded reference) and
    ``seconds`` (float, its wall time [s])."""
    runs = []
    for path in sorted(glob.glob(os.path.join(RESULTS, scenario, "*_runs.csv"))):
        middle = os.path.basename(path)[len(scenario) + 1:-len("_runs.csv")]
        for row in read_csv(path):
            seconds = row.get("wall_s") or row.get("wall_time_s")
            if seconds:
                derived = {"preset": middle} if middle else {}
                if "sand" in row:
                    derived["unsanded"] = "no" if row["sand"] else "yes"
                runs.append(dict(row, seconds=float(seconds), **derived))
    return runs


def option_values(args: "argparse.Namespace") -> dict:
    """A scenario's parsed command line (the table's cells and the parser's defaults) as a table types it: option name
    without dashes -> text, a quantity in its typed unit (GPa, mm, m/s; several values separated by spaces), a switch
    ``yes`` or ``no``, a choice as it is; options that are None (a default worked out later) and values of other kinds
    are left out."""
    values = {}
    for dest, value in vars(args).items():
        name = dest.replace("_", "-")
        if value is None:
            continue
        if isinstance(value, bool):
            values[name] = "yes" if value else "no"
        elif find_quantity(SWEPT_INPUTS, name) is not None:
            factor = find_quantity(SWEPT_INPUTS, name).factor
            many = value if isinstance(value, (list, tuple)) else [value]
            values[name] = " ".join(f"{v / factor:.12g}" for v in many)
        elif isinstance(value, (str, int, float)):
            values[name] = str(value)
    return values


def expected_seconds(values: dict, runs: list) -> float:
    """The expected wall time of a table row [s]: the median of the :func:`committed_runs` that agree with its
    ``values`` (:func:`option_values`; an empty text is left out), plus :data:`START_S`; None if none does."""
    cells = {}
    for k, v in values.items():
        if v != "":
            if k in INVERTED:
                k, v = INVERTED[k], {"yes": "no", "no": "yes"}.get(v.lower(), v)
            cells[COLUMNS.get(k, k.replace("-", "_"))] = v

    def alike(r):
        exact = [k for k in EMPTY_DEFAULT if k in r]      # empty there is the default, not "any"
        return all(_same(v, r[k]) for k, v in cells.items() if k in r and r[k] not in ("", None) and k not in exact) \
            and all(_same(cells.get(k, ""), r[k] or "") for k in exact)
    seconds = [r["seconds"] for r in runs if alike(r)]
    return START_S + statistics.median(seconds) if seconds else None
