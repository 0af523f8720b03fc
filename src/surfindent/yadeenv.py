"""Locate Debian's YADE and make ``import yade`` work from plain ``/usr/bin/python3``.

Debian installs YADE's Python modules in ``/usr/lib/<multiarch>/yade-double/py``, a
folder that is not on python3's path (Debian 12's dist-packages link is broken, Debian 13
has none). YADE itself finds its plugin libraries under ``$YADE_PREFIX/lib/<multiarch>/
yade-double`` (``/usr`` when unset), so a prefix of symlinks plus our plugin loads it
without root.
"""
import os
import sys
import sysconfig

MULTIARCH = sysconfig.get_config_var("MULTIARCH") or "x86_64-linux-gnu"
SYSTEM_PREFIX = "/usr"


def lib_dir(prefix=None):
    """YADE's plugin folder under ``prefix`` (default: $YADE_PREFIX or /usr)."""
    prefix = prefix or os.environ.get("YADE_PREFIX", SYSTEM_PREFIX)
    return os.path.join(prefix, "lib", MULTIARCH, "yade-double")


def py_dir(prefix=None):
    """Folder holding YADE's ``yade`` Python package."""
    return os.path.join(lib_dir(prefix), "py")


def ensure_importable(prefix=None):
    """Put YADE's Python folder on sys.path (first) and set YADE_PREFIX if given.

    Must run before the first ``import yade``: YADE reads YADE_PREFIX at import.
    Raises RuntimeError with a hint when YADE is not installed.
    """
    if prefix:
        os.environ["YADE_PREFIX"] = os.path.abspath(prefix)
    path = py_dir(prefix)
    if not os.path.isfile(os.path.join(path, "yade", "__init__.py")):
        raise RuntimeError(
            f"YADE's Python package not found in {path}: install Debian's 'yade' package "
            "(./run.sh demo does it) or point YADE_PREFIX at a prefix made by the build.")
    if path not in sys.path:
        sys.path.insert(0, path)
    return path
