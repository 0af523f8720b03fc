"""HDF5 results that are safe to interrupt and carry what is needed to reproduce them.

``write_results`` writes to a temporary file beside the target and renames it into place,
so an interrupted run leaves either no file or the previous valid one, never a truncated
one. Every file records the inputs (attributes of group ``inputs``) and the versions of
the tools (group ``versions``); ``is_complete`` tells a finished file from anything else.
"""
import json
import os
import platform
import subprocess
import tempfile

import numpy as np

COMPLETE = "surfindent_complete"


def versions():
    """Versions of surfindent, YADE, Python, numpy, h5py, Debian, and the git commit."""
    import h5py
    from . import __version__
    out = {"surfindent": __version__, "python": platform.python_version(), "numpy": np.__version__,
           "h5py": h5py.__version__}
    try:
        import yade.config
        out["yade"] = yade.config.version
        out["yade_features"] = " ".join(f for f in yade.config.features if f)
    except ImportError:
        out["yade"] = "not loaded"
    try:
        with open("/etc/debian_version") as f:
            out["debian"] = f.read().strip()
    except OSError:
        out["debian"] = "unknown"
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        commit = subprocess.run(["git", "-C", here, "describe", "--always", "--dirty"], capture_output=True,
                                text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = ""
    out["git_commit"] = commit or "unknown"
    return out


def _attr(value):
    """An HDF5-storable attribute value (dicts, lists of mixed types and None as JSON)."""
    if value is None or isinstance(value, (dict, list, tuple)) and not _numeric(value):
        return json.dumps(value)
    return value


def _numeric(seq):
    try:
        return np.asarray(seq).dtype.kind in "biuf"
    except (ValueError, TypeError):
        return False


def write_results(path, datasets, inputs, units=None, groups=None, scalars=None):
    """Write an HDF5 file atomically.

    datasets: name -> array; inputs: name -> scalar/str/list (the run's parameters and
    seed); units: dataset name -> unit string (stored as the dataset's ``units`` attribute);
    groups: group name -> {dataset name -> array} for nested data; scalars: name -> value
    of run facts (time step, wall time, ...) stored as attributes of the file.
    """
    import h5py
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".h5", dir=folder)
    os.close(fd)
    try:
        with h5py.File(tmp, "w") as f:
            for name, data in datasets.items():
                d = f.create_dataset(name, data=np.asarray(data))
                if units and name in units:
                    d.attrs["units"] = units[name]
            for gname, content in (groups or {}).items():
                g = f.create_group(gname)
                for name, data in content.items():
                    g.create_dataset(name, data=np.asarray(data))
            g = f.create_group("inputs")
            for k, v in inputs.items():
                g.attrs[k] = _attr(v)
            g = f.create_group("versions")
            for k, v in versions().items():
                g.attrs[k] = v
            for k, v in (scalars or {}).items():
                f.attrs[k] = _attr(v)
            f.attrs[COMPLETE] = True
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)   # mkstemp makes 0600; give the usual file mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def is_complete(path):
    """True if ``path`` is an HDF5 file that ``write_results`` finished."""
    import h5py
    try:
        with h5py.File(path, "r") as f:
            return bool(f.attrs.get(COMPLETE, False))
    except (OSError, ValueError):
        return False
