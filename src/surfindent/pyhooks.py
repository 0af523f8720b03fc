"""Run Python callables from inside YADE's loop (PyRunner), without global names.

A PyRunner's command is a string executed in ``__main__``; ``runner`` registers the
callable here under a name and gives the PyRunner a command that finds it.
"""
HOOKS = {}


def runner(name, fn, iter_period=1, init_run=True):
    """A PyRunner calling ``fn()`` every ``iter_period`` steps (from the first if init_run)."""
    from yade.wrapper import PyRunner
    HOOKS[name] = fn
    return PyRunner(command=f"import surfindent.pyhooks as _h; _h.HOOKS[{name!r}]()", iterPeriod=iter_period,
                    initRun=init_run, label=name)
