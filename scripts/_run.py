"""The one bootstrap of the scripts: the right Python, the package on the path, the command's main.

Every ``scripts/NAME.py`` runs this file (with ``runpy``, ``command`` = NAME), which
imports ``surfindent.cli.NAME`` from ``src/`` and exits with the status its ``main(argv)``
returns (through :func:`surfindent.cli.entry.run`: one-line errors, Ctrl-C). It works the
same under ``yade -x scripts/NAME.py`` and started directly (``scripts/NAME.py``,
``python3 scripts/NAME.py``). YADE, numpy and h5py are Debian's packages for Debian's
``/usr/bin/python3``: started by another Python (pyenv, conda, a venv), the script starts
itself again with Debian's.
"""
import importlib
import os
import sys

DEBIAN_PYTHON = "/usr/bin/python3"
_script = os.path.join(os.path.dirname(os.path.abspath(__file__)), command + ".py")  # noqa: F821 (given by the script)

if "yade" not in sys.modules and os.path.realpath(sys.executable) != os.path.realpath(DEBIAN_PYTHON):
    if not os.path.exists(DEBIAN_PYTHON):
        sys.exit(f"{command}: error: this needs Debian's {DEBIAN_PYTHON} with its python3-numpy, "  # noqa: F821
                 f"python3-h5py and yade packages (./run.sh deps installs them); it was started with "
                 f"{sys.executable}")
    os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON, _script, *sys.argv[1:]])

sys.argv[0] = _script  # runpy gave this file's name: --help and errors name the command
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "src"))
from surfindent.cli import entry  # noqa: E402

sys.exit(entry.run(importlib.import_module(f"surfindent.cli.{command}").main, sys.argv[1:], command))  # noqa: F821
