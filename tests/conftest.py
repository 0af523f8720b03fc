"""Test set-up: the package from src/, Debian's YADE with the freshly built plugin.

The plugin is taken from the prefix the build makes (build/prefix, or
$SURFINDENT_YADE_PREFIX), not from an older copy installed system-wide.
"""
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))

from surfindent import yadeenv  # noqa: E402

PREFIX = os.environ.get("SURFINDENT_YADE_PREFIX", os.path.join(ROOT, "build", "prefix"))
if not os.path.isdir(yadeenv.lib_dir(PREFIX)):
    raise pytest.UsageError(f"no YADE prefix with the plugin at {PREFIX}: run ./run.sh build first")
yadeenv.ensure_importable(PREFIX)
import yade  # noqa: E402,F401  (loads the plugins under the prefix)


@pytest.fixture(autouse=True)
def fresh_scene():
    """Every test starts and ends with an empty YADE scene."""
    from yade import O
    from surfindent import pyhooks, reference
    O.reset()
    yield
    O.reset()
    reference.ACTIVE.clear()
    pyhooks.HOOKS.clear()
