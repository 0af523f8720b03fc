"""Run Python callables from inside YADE's loop (PyRunner), without global names.

A PyRunner's command is a string executed in ``__main__``; :func:`runner` registers the
callable here under a name and gives the PyRunner a command that finds it. A scene read
back by ``O.load`` keeps the commands, so the callables must be registered again under the
same names in the process that loads it.
"""
from typing import TYPE_CHECKING

if TYPE_CHECKING:   # for annotations only: YADE is imported inside the functions that use it
    import yade.wrapper

HOOKS = {}


def runner(name: str, fn, iter_period: int = 1, init_run: bool = True) -> "yade.wrapper.PyRunner":
    """A PyRunner calling ``fn()``.

    Parameters
    ----------
    name : str
        Name of the hook, also the PyRunner's label.
    fn : callable
        Called without arguments.
    iter_period : int, optional
        Steps between calls.
    init_run : bool, optional
        Call it at the first step too.

    Returns
    -------
    yade.wrapper.PyRunner
    """
    from yade.wrapper import PyRunner
    HOOKS[name] = fn
    return PyRunner(command=f"import surfindent.dem.hooks as _h; _h.HOOKS[{name!r}]()", iterPeriod=iter_period,
                    initRun=init_run, label=name)


def stop_after_this_step() -> None:
    """From inside a hook: end ``O.run`` once the current step is complete.

    ``O.pause()`` from inside the loop is not that: it lets ``O.run(n, True)`` return as soon
    as it is called, while YADE's thread still runs the rest of the step's engines, so the
    caller may read the run's records before the hooks after this one have written them
    (a crushing run killed and resumed came out one record longer than the uninterrupted
    one). ``O.stopAtIter`` is checked by YADE after the whole step.
    """
    from yade import O
    O.stopAtIter = O.iter + 1
