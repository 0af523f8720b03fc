"""The command-line options the entry points share, typed in the units of :mod:`surfindent.models.units`.

Every physical option converts its value to SI as it is parsed (``type`` is
:meth:`Quantity.check`: a value outside the quantity's plausible range, such as Pa typed
where GPa is asked, is refused with a message that names the unit, before any work),
and its default is given in the typed unit, so ``args.rs`` is in metres whether the user
typed ``--rs 0.15`` or left the default. ``--help`` states the unit and the default of
every option. Abbreviated option names are not accepted (``--hard 2`` is an error, not
``--hardness 2``).
"""
import argparse
import os
import sys
import tempfile

from ..dem.reference_rule import DEFAULT_MOTION, MOTIONS
from ..dem.surface import IMPLEMENTATIONS
from ..models.grid import CONVENTIONS
from ..models.units import quantity
from ..paths import OUT, REPO, RESULTS


class _Parser(argparse.ArgumentParser):
    """argparse's parser with one-line errors: ``<prog>: error: <message> (see --help)``, exit 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def parser(description: str, **kw) -> argparse.ArgumentParser:
    """An argument parser that refuses abbreviated option names and reports errors in one line.

    Parameters
    ----------
    description : str
        First line of ``--help``.
    **kw
        More keywords of ``argparse.ArgumentParser``.

    Returns
    -------
    argparse.ArgumentParser
    """
    return _Parser(description=description, allow_abbrev=False, **kw)


def add_quantity(ap, name: str, default, help: str = None, **kw) -> None:
    """Add a physical option of :data:`surfindent.models.units.QUANTITIES`.

    Parameters
    ----------
    ap : argparse.ArgumentParser or argument group
    name : str
        Option name without dashes, e.g. ``"rs"``.
    default : float or list of float or None
        In the typed unit (e.g. mm); converted like a typed value.
    help : str, optional
        Replaces the quantity's own help text.
    **kw
        More keywords of ``add_argument`` (e.g. ``nargs="+"``).
    """
    q = quantity(name)
    unit = f" [{q.unit}]" if q.unit != "-" else ""
    shown = " ".join(f"{v:g}" for v in default) if isinstance(default, (list, tuple)) else \
        (f"{default:g}" if default is not None else "none")
    if isinstance(default, (list, tuple)):
        default = [q.to_si(v) for v in default]
    elif default is not None:
        default = q.to_si(default)
    ap.add_argument(f"--{name}", type=_checked(q), default=default,
                    help=f"{help or q.help}{unit} (default {shown})", **kw)


def _checked(q):
    """argparse type of a quantity: SI value, or argparse's one-line error naming unit and range."""
    def to_si(text):
        try:
            return q.check(text)
        except ValueError as e:
            raise argparse.ArgumentTypeError(str(e)) from None
    to_si.__name__ = q.name
    return to_si


def add_grid(ap, rs: float, ov: float) -> None:
    """``--rs`` [mm], ``--ov`` and ``--grid-convention``.

    Parameters
    ----------
    ap : argparse.ArgumentParser
    rs : float
        Default [mm].
    ov : float
        Default.
    """
    add_quantity(ap, "rs", rs)
    add_quantity(ap, "ov", ov)
    ap.add_argument("--grid-convention", choices=CONVENTIONS, default="tiling",
                    help="which spheres make the plate: tiling (default: the cells tile it, a_s = cell area) or "
                         "paper (the grown spheres lie inside the 1 cm plate, as Suhr et al.: a_s 2-10 %% larger)")


def add_rule(ap) -> None:
    """``--implementation cpp|reference`` and ``--motion velocity|position`` of the flow rule.

    Parameters
    ----------
    ap : argparse.ArgumentParser
    """
    ap.add_argument("--implementation", choices=IMPLEMENTATIONS, default="cpp",
                    help="flow rule: the C++ engine (default) or the pure-Python reference (slow)")
    ap.add_argument("--motion", choices=MOTIONS, default=DEFAULT_MOTION,
                    help=f"yielding spheres move by their velocity or by a position update (the paper's); "
                         f"default {DEFAULT_MOTION}")


def add_quiet(ap) -> None:
    """``--quiet``: no progress lines.

    Parameters
    ----------
    ap : argparse.ArgumentParser
    """
    ap.add_argument("--quiet", action="store_true", help="no progress lines")


def add_checkpoints(ap, every: int, what: str = "<out without .h5>.ckpt") -> None:
    """``--checkpoint-dir`` and ``--checkpoint-every``.

    Parameters
    ----------
    ap : argparse.ArgumentParser
    every : int
        Default steps between checkpoints.
    what : str, optional
        The default folder, for the help text.
    """
    ap.add_argument("--checkpoint-dir", default=None, help=f"checkpoint folder (default {what})")
    ap.add_argument("--checkpoint-every", type=int, default=every,
                    help=f"steps between checkpoints; a run started again with the same options resumes from "
                         f"the last one (default {every})")


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1.

    Parameters
    ----------
    text : str

    Returns
    -------
    int
    """
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text} must be >= 1")
    return value


def add_threads(ap) -> None:
    """``--threads``: YADE's OpenMP threads.

    Parameters
    ----------
    ap : argparse.ArgumentParser
    """
    ap.add_argument("--threads", type=positive_int, default=None,
                    help="YADE's threads; results differ with the count in the last digits (summation order) "
                         "(default $OMP_NUM_THREADS, else 1; under 'yade -jN' the launcher's N)")


def start_yade(args=None) -> None:
    """Import YADE quietly, with ``args.threads`` threads when given (see :func:`add_threads`).

    Parameters
    ----------
    args : argparse.Namespace, optional
    """
    threads = getattr(args, "threads", None)
    if threads is not None:
        os.environ["OMP_NUM_THREADS"] = str(threads)
    from ..dem.locate import ensure_importable
    ensure_importable()


def add_output(ap, default, what: str = "HDF5 output file", shown: str = None) -> None:
    """``--out`` and ``--force`` (an existing output is refused without it).

    Parameters
    ----------
    ap : argparse.ArgumentParser
    default : str or None
        Default path (None: the command makes one from its inputs).
    what : str, optional
        What the file is, for the help text.
    shown : str, optional
        The default as the help shows it (default: ``default`` relative to the checkout).
    """
    if shown is None:
        shown = os.path.relpath(default, REPO) if default and default.startswith(REPO + os.sep) else default
    ap.add_argument("--out", default=default, help=f"{what} (default {shown})")
    ap.add_argument("--force", action="store_true", help="replace --out if it exists (default: refuse)")


def check_output(ap, path: str, force: bool, option: str = "--out") -> None:
    """Refuse, before any work, an output that exists (without ``--force``) or cannot be written.

    Parameters
    ----------
    ap : argparse.ArgumentParser
        Its ``error`` reports the refusal (one line, exit status 2).
    path : str
    force : bool
        Whether an existing file may be replaced.
    option : str, optional
        The option's name, for the message.
    """
    path = os.path.abspath(path)
    if os.path.isdir(path):
        ap.error(f"{option} {path} is a folder, not a file")
    if os.path.exists(path) and not force:
        ap.error(f"{option} {path} exists: give --force to replace it, or another {option}")
    folder = os.path.dirname(path)
    try:
        os.makedirs(folder, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".write-test-"):
            pass
    except OSError as e:
        ap.error(f"{option} {path} cannot be written: {e.strerror or e}")


def announce_checkpoints(out: str, own: str = None, key: dict = None) -> None:
    """Say, at the start of a run, that it resumes, and which other runs beside it never finished.

    Parameters
    ----------
    out : str
        The run's output file: checkpoint folders beside it are looked at.
    own : str, optional
        The run's own checkpoint folder.
    key : dict, optional
        The run's checkpoint key (with ``own``): a checkpoint of another run is refused here,
        before any work, with the one-line error of :func:`surfindent.dem.checkpoint.latest`.
    """
    from ..dem import checkpoint
    own = os.path.abspath(own) if own else None
    if own is not None and key is not None:
        step = checkpoint.resumable_step(own, key)
        if step is not None:
            print(f"resuming from the checkpoint at step {step} in {own}", flush=True)
    for path, step in checkpoint.unfinished(os.path.dirname(os.path.abspath(out))):
        if os.path.abspath(path) != own:
            print(f"note: {path} holds a run stopped at step {step}: its own command resumes it "
                  "(delete the folder if it is not wanted)", file=sys.stderr, flush=True)


def add_report_folders(ap, scenario: str) -> None:
    """``--runs-dir`` and ``--out-dir`` of a summary-and-figures command, both ``out/<scenario>`` by default.

    Summaries and figures are written under ``out/``; the committed ones under
    ``data/results/<scenario>`` are replaced only when ``--out-dir`` names that folder.

    Parameters
    ----------
    ap : argparse.ArgumentParser
    scenario : str
        e.g. ``"impact"``.
    """
    ap.add_argument("--runs-dir", default=os.path.join(OUT, scenario),
                    help=f"folder of the run files (default out/{scenario})")
    ap.add_argument("--out-dir", default=os.path.join(OUT, scenario),
                    help=f"folder the summary and figures are written to (default out/{scenario}; "
                         f"data/results/{scenario} replaces the committed ones)")


def summary_to_read(out_dir: str, name: str, scenario: str) -> str:
    """The summary a figure is drawn from: the one in ``out_dir``, else the committed one (said so).

    Parameters
    ----------
    out_dir : str
    name : str
        File name of the summary.
    scenario : str
        Its folder under ``data/results``.

    Returns
    -------
    str
        The path to read (``out_dir``'s when neither exists: its reader says what is missing).
    """
    path = os.path.join(out_dir, name)
    committed = os.path.join(RESULTS, scenario, name)
    if not os.path.exists(path) and os.path.exists(committed):
        print(f"no {path}: drawing from the committed {os.path.relpath(committed, REPO)}")
        return committed
    return path


def die(message: str) -> None:
    """Stop with a one-line error on stderr and exit status 2 (as argparse does).

    Parameters
    ----------
    message : str

    Raises
    ------
    SystemExit
    """
    print(f"{os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    raise SystemExit(2)
