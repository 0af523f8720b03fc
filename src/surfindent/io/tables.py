"""CSV tables of results (one row a run or a grid), written atomically."""
import csv
import os

from . import atomic


def write_csv(path: str, columns, rows, header=None) -> None:
    """Write rows of dicts as a CSV file, atomically.

    Parameters
    ----------
    path : str
    columns : sequence of str
        The columns, in order (keys of the rows).
    rows : iterable of dict
        Values are written as they are (format floats before, if wanted).
    header : str or list of str, optional
        Comment line(s) written first, each as '# ...'.
    """
    lines = [header] if isinstance(header, str) else list(header or [])
    with atomic.replacing(path, suffix=".csv") as tmp:
        with open(tmp, "w", newline="", encoding="utf-8") as f:
            for line in lines:
                f.write(f"# {line}\n")
            w = csv.DictWriter(f, fieldnames=list(columns))
            w.writeheader()
            w.writerows(rows)


def read_csv(path: str) -> list:
    """The rows of a CSV file written by :func:`write_csv` ('#' comment lines skipped).

    Parameters
    ----------
    path : str

    Returns
    -------
    list of dict
        Text values; none if the file does not exist.
    """
    if not os.path.exists(path):
        return []
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))
