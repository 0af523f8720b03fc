"""How every command runs: one-line errors with exit status 2, and Ctrl-C as a normal stop.

:func:`run` calls a command's ``main(argv)``. A ValueError or OSError (bad input, a missing
or unreadable file, an output that cannot be written) is printed as one line,
``<command>.py: error: <message>``, with exit status 2, no traceback
(``SURFINDENT_DEBUG=1`` shows it). Ctrl-C prints the step the run had reached and that the
same command starts it again, from its last checkpoint for the scenarios that write them
(compression, crushing, sample preparation), with exit status 130.
"""
import os
import sys


def current_step() -> int:
    """The step of YADE's current scene, or -1 if YADE is not loaded.

    Returns
    -------
    int
    """
    if "yade" not in sys.modules:
        return -1
    from yade import O
    return O.iter


def interrupted(name: str) -> int:
    """Say where Ctrl-C stopped the run and how to go on.

    Parameters
    ----------
    name : str
        The command, for the message.

    Returns
    -------
    int
        130, the exit status of a run stopped by SIGINT.
    """
    step = current_step()
    where = f" at step {step}" if step >= 0 else ""
    print(f"\n{name}: interrupted{where}; run the same command to resume (runs with checkpoints go on from the "
          "last one, the others start again)", file=sys.stderr)
    if step >= 0:
        # Ctrl-C may have been taken while YADE's simulation thread was running (O.run's
        # wait gives way to signals): the normal exit would wait for that thread, which
        # waits for the Python lock. Every file is written atomically, so nothing is lost
        # by leaving at once.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(130)
    return 130


def run(main, argv: list, name: str) -> int:
    """Run a command's main function.

    Parameters
    ----------
    main : callable
        ``main(argv) -> int``.
    argv : list of str
    name : str
        The command's name (``NAME`` of ``scripts/NAME.py``), for messages.

    Returns
    -------
    int
        The exit status.
    """
    name = f"{name}.py"
    try:
        return main(argv) or 0
    except KeyboardInterrupt:
        return interrupted(name)
    except RuntimeError as e:
        # Ctrl-C inside a Python call made by YADE's C++ (a PyRunner, O.load) comes back as
        # YADE's RuntimeError quoting the KeyboardInterrupt
        if "KeyboardInterrupt" in str(e):
            return interrupted(name)
        raise
    except BrokenPipeError:
        # the reader of the output went away (``| head``): stop quietly, as a Unix tool does
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except (ValueError, OSError) as e:
        if os.environ.get("SURFINDENT_DEBUG"):
            raise
        print(f"{name}: error: {e} (SURFINDENT_DEBUG=1 shows where)", file=sys.stderr)
        return 2
