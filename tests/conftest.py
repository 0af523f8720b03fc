"""Test set-up: the package from src/; Debian's YADE with the freshly built plugin, for the
tests marked ``yade``.

The plugin is taken from the prefix the build makes (build/prefix, or
$SURFINDENT_YADE_PREFIX), not from an older copy installed system-wide. Without that prefix
(a machine with only numpy, scipy, h5py and matplotlib), ``python3 -m pytest -m "not yade"``
runs the rest; selecting a ``yade`` test there is a usage error that says to build.
"""
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))

from surfindent.dem import hooks, locate  # noqa: E402

PREFIX = os.environ.get("SURFINDENT_YADE_PREFIX", os.path.join(ROOT, "build", "prefix"))
YADE_LOADED = False
TEST_THREADS = int(os.environ.get("SURFINDENT_TEST_THREADS", "1"))   # YADE's threads in this process
if os.path.isdir(locate.lib_dir(PREFIX)):
    # the tests' own process runs YADE on one thread (SURFINDENT_TEST_THREADS threads if
    # set: tests/test_openmp.py reruns the engine's cross-checks so, on every core, to
    # exercise its OpenMP loop; one thread per process is what makes `-n 2` pay on two
    # cores). OpenMP reads the count when YADE loads, and the scripts the tests start must
    # not inherit it: they keep their own default of one thread. Waiting threads sleep
    # (OMP_WAIT_POLICY=PASSIVE) rather than spin, or a busy machine (two suites, a long
    # run beside) makes every parallel loop of the tests crawl.
    saved = {k: os.environ.get(k) for k in ("OMP_NUM_THREADS", "OMP_WAIT_POLICY")}
    os.environ.update(OMP_NUM_THREADS=str(TEST_THREADS), OMP_WAIT_POLICY="PASSIVE")
    locate.ensure_importable(PREFIX)
    import yade  # noqa: E402,F401  (loads the plugins under the prefix)
    for k, v in saved.items():
        if v is None:
            del os.environ[k]
        else:
            os.environ[k] = v
    YADE_LOADED = True


# The files that take longest, run first: with -n 2 --dist loadfile each worker takes the next file in the
# collection's order, and the README's examples (one test of 3-6 min) collected near the end kept one worker busy
# minutes after the other had finished (measured 2026-12-25: test_readme_examples 337 s, test_agglomerate and
# test_crushing about 5 min each in all, test_energy 4 min).
LONG_FIRST = ("test_readme_examples.py", "test_crushing.py", "test_agglomerate.py", "test_shearing.py",
              "test_energy.py")


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config, items):
    """After -m has deselected, refuse to run YADE tests without the build; then the long files first
    (:data:`LONG_FIRST`), the rest in their order."""
    if not YADE_LOADED and any(item.get_closest_marker("yade") for item in items):
        raise pytest.UsageError(f"no YADE prefix with the plugin at {PREFIX}: run ./run.sh build first, "
                                "or deselect the YADE tests with -m 'not yade'")
    rank = {name: k for k, name in enumerate(LONG_FIRST)}
    items.sort(key=lambda item: rank.get(os.path.basename(str(item.fspath)), len(LONG_FIRST)))


@pytest.fixture(autouse=True)
def fresh_scene(request):
    """Every YADE test starts and ends with an empty YADE scene and no Python hooks."""
    if request.node.get_closest_marker("yade") is None:
        yield
        return
    from yade import O
    O.reset()
    yield
    O.reset()
    hooks.HOOKS.clear()


def error_of_next_step(capfd) -> str:
    """The error an engine raises in the next step, whether YADE re-raises it or only logs it.

    :func:`surfindent.dem.hooks.run` raises either way; when YADE's ``O.wait()`` missed the
    engine's error (see there), its message is only in the log. Fails the test if the step
    completed.
    """
    from yade import O
    start = O.iter
    capfd.readouterr()
    try:
        hooks.run(1)
    except RuntimeError as e:
        message = str(e)
    else:
        pytest.fail("the step completed without an error")
    if "with no error passed to Python" in message:
        message = capfd.readouterr().err
        assert "Exception occured" in message
    assert O.iter == start
    return message
