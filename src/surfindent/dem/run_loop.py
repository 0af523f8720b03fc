"""The one loop of a long run with checkpoints: compression, crushing, sample preparation.

A run is a subclass of :class:`CheckpointedRun` that says what it is (its key, its scene, its hooks, what one advance
does, when it is finished); :meth:`CheckpointedRun.run` does the rest, the same way for every run: (1) it looks for a
checkpoint of the run's key (:func:`surfindent.io.checkpoint_files.latest`); (2) it builds the run's scene
(:meth:`~CheckpointedRun.setup`), then either starts afresh (:meth:`~CheckpointedRun.start`) or reads the checkpoint's
scene back and hands its records to the run (:meth:`~CheckpointedRun.resume`); (3) it attaches the run to the scene
(:meth:`attach`): the surfaces' engines, the hooks' callables by name (their PyRunners are added to ``O.engines`` if the
scene lacks them), the periodic VTK writer, and whatever else the run refetches (:meth:`~CheckpointedRun.after_load`);
(4) until the run is finished, it advances it (:meth:`~CheckpointedRun.advance`, by default ``hooks.run`` of one chunk
of steps, about a second's: :func:`chunk_steps`), stops it past its step limit, writes a checkpoint when one is due
(:func:`~surfindent.dem.checkpoint.due`), reads it straight back (:func:`~surfindent.dem.checkpoint.write_and_reload`)
and attaches the run again, and reports progress every ``progress_every_s`` seconds and at the end; (5) it writes the
last VTK files. A finished run can also leave its final state for another run to start from
(:meth:`CheckpointedRun.save_final_state`).

The run's ``state`` dict (JSON-able, in every checkpoint) holds the loop's own entries besides the run's: ``wall_s``
(wall time spent advancing, summed over every process that worked on the run) [s], ``last_checkpoint`` (step),
``reload_steps`` (the steps the scene was read back at), ``surfaces`` (the reference rule's state by surface label),
``versions`` (those of the process that started the run: :func:`surfindent.io.hdf5.versions`) and ``resumes`` (the step
and git commit of every process that resumed it), which :meth:`CheckpointedRun.provenance` gives the run file.

Fault injection for tests: with the environment variable :data:`KILL_AFTER_CHECKPOINT` set to N, the process kills
itself (SIGKILL, as a crash) right after its N-th checkpoint, so a test of kill-and-resume stops the run at a known
checkpoint without polling for it."""
import os
import signal
import time
from dataclasses import dataclass
from typing import Callable, Optional

from . import checkpoint, hooks, vtk_output
from .engines import find_engine
from ..io import atomic, checkpoint_files, hdf5

KILL_AFTER_CHECKPOINT = "SURFINDENT_KILL_AFTER_CHECKPOINT"
CHUNK_STEPS = 2000        # most steps between the loop's looks (progress, checkpoints, signals)
CHUNK_SECONDS = 1.0       # [s] the wall time a chunk aims at: Ctrl-C and SIGTERM take effect when it ends
FIRST_CHUNK_STEPS = 10    # a process's first chunk, before its pace is known


def chunk_steps(pace: Optional[float], iteration: int, last_checkpoint: int, every: int) -> int:
    """The steps (>= 1) of the loop's next chunk (one ``O.run``), at ``pace`` (steps per second of the last chunk [1/s];
    None before the first), from step ``iteration``, ``last_checkpoint`` the step of the last checkpoint (or of the
    start), ``every`` the checkpoint interval [steps].

    YADE's ``O.run(n, True)`` holds Python's signal handlers off until its n steps are done (its ``wait()`` sleeps in
    C++), so Ctrl-C or SIGTERM takes effect only at the end of a chunk: 2,000 steps were 80-280 s late in a full
    crushing or shearing. A chunk is therefore about :data:`CHUNK_SECONDS` of steps at the last chunk's pace, at most
    :data:`CHUNK_STEPS`, and it never runs past the next checkpoint step, so checkpoints fall every ``every`` steps
    whatever the pace (a checkpoint's reload changes the run's numbers, so its steps must not move); the chunks' ends
    change nothing else (a run ends from its own hooks, :func:`surfindent.dem.hooks.stop_after_this_step`)."""
    n = FIRST_CHUNK_STEPS if pace is None else int(pace * CHUNK_SECONDS)
    to_checkpoint = every - (iteration - last_checkpoint) % every
    return max(1, min(n, CHUNK_STEPS, to_checkpoint))


def append_record(rec: dict, values: dict) -> None:
    """Add one step's record to the run's records (a list per name): a second record of the same step (``iteration``:
    the record hook and a run's last record by its control hook fall on one step) replaces the first, so that the
    records run strictly forward in steps.

    Parameters
    ----------
    rec : dict of list
        The run's records, each a list with one value per record.
    values : dict
        This record's values by name, ``iteration`` among them.
    """
    if rec["iteration"] and rec["iteration"][-1] == values["iteration"]:
        for v in rec.values():
            v.pop()
    for k, v in values.items():
        rec[k].append(v)


@dataclass(frozen=True)
class Hook:
    """A callable run from inside YADE's loop by a PyRunner (:func:`surfindent.dem.hooks.runner`)."""
    name: str                   # the hook's name and the PyRunner's label
    fn: Callable[[], None]
    every: int = 1              # steps between calls
    first_step: bool = True     # called at the first step too (PyRunner.initRun)


class CheckpointedRun:
    """Base of a long run: the loop of the module's doc in :meth:`run`.

    ``name``: the run's kind ("compression"), for messages and the VTK hook's label; ``checkpoint_dir``: folder of its
    checkpoint (None: no checkpoints); ``checkpoint_every`` [steps], >= 1 (ValueError otherwise,
    :func:`~surfindent.dem.checkpoint.check_interval`); ``progress``: given to :meth:`report` (None: no progress), every
    ``progress_every_s`` [s]; ``max_steps``: steps this process may run before the run is stopped as stuck (None: no
    limit). Attributes: ``state``, the run's JSON-able state (module doc), in every checkpoint; ``resumed_from``, the
    step it resumed from, if it did; ``vtk_output``, its VTK writer or None (set by :meth:`setup`), written every
    ``every`` steps and at the end."""

    def __init__(self, name: str, checkpoint_dir: Optional[str], checkpoint_every: int, progress=None,
                 progress_every_s: float = 30.0, max_steps: Optional[int] = None):
        self.name = name
        self.checkpoint_dir = checkpoint_dir
        self.checkpoint_every = checkpoint.check_interval(checkpoint_every)
        self.progress = progress
        self.progress_every_s = progress_every_s
        self.max_steps = max_steps
        self.state = {}
        self.resumed_from = None
        self.vtk_output = None
        self._checkpoints_written = 0
        self._advance_t0 = None
        self._pace = None            # steps per second of the last chunk (:func:`chunk_steps`)

    def run_key(self) -> dict:
        """The identity of the run's checkpoints: :meth:`key` and ``checkpoint_every``, since the steps a run is read
        back at change its numbers (:mod:`surfindent.dem.checkpoint`): a run started again with another interval does
        not resume a checkpoint of this one."""
        return dict(self.key(), checkpoint_every=self.checkpoint_every)

    def loop_inputs(self) -> dict:
        """What the loop itself adds to a run's inputs in its file: ``checkpoint_every`` [steps], 0 for a run without
        checkpoints (never read back)."""
        return dict(checkpoint_every=self.checkpoint_every if self.checkpoint_dir else 0)

    # -- what a run says about itself (overridden)
    def key(self) -> dict:
        """The run's identity for its checkpoints (its inputs)."""
        raise NotImplementedError

    def setup(self, resuming: bool) -> None:
        """Build the run's scene and Python handles (before a checkpoint's scene is read back over it, when
        ``resuming``)."""

    def start(self) -> None:
        """Set the state of a fresh run (the scene is built)."""

    def resume(self, saved: checkpoint_files.Checkpoint) -> None:
        """Take the records and state of a checkpoint (its scene has been read back)."""
        self.state = saved.state

    def hooks(self) -> list:
        """The run's PyRunners, as :class:`Hook`."""
        return []

    def surfaces(self) -> list:
        """The run's surfaces (:class:`~surfindent.dem.surface.Surface`), reattached after every read-back."""
        return []

    def after_load(self) -> None:
        """Fetch again whatever else refers to the scene's objects (called by :meth:`attach`)."""

    def finished(self) -> bool:
        """Whether the run has done its last step: by default, ``state["done"]``, which the run's own hooks set."""
        return bool(self.state.get("done", False))

    def advance(self) -> None:
        """Run one chunk of :func:`chunk_steps` steps."""
        from yade import O
        start, t0 = O.iter, time.time()
        hooks.run(chunk_steps(self._pace, O.iter, self.state["last_checkpoint"], self.checkpoint_every))
        self._pace = (O.iter - start) / max(time.time() - t0, 1e-6)

    def checkpoint_records(self) -> tuple:
        """``(records, snapshots)``, JSON-able dicts: the run's records to keep in a checkpoint besides ``state``."""
        return {}, {}

    def report(self, timing: dict) -> None:
        """Tell ``progress`` how the run goes (called every ``progress_every_s`` and at the end): ``timing`` holds
        iteration, steps_per_s (since the last report), elapsed_s (this process) and seconds (since the last report)."""

    def stuck(self) -> str:
        """The message of the RuntimeError raised past ``max_steps``."""
        return f"{self.name} did not end within {self.max_steps} steps"

    # -- the loop
    def wall_s(self) -> float:
        """Wall time spent advancing the run so far, the current advance included [s]."""
        now = 0.0 if self._advance_t0 is None else time.time() - self._advance_t0
        return self.state.get("wall_s", 0.0) + now

    def attach(self) -> None:
        """Attach the run to YADE's current scene (the module's step 3)."""
        from yade import O
        for s in self.surfaces():
            s.reattach()
        declared = self.hooks()
        for h in declared:
            hooks.HOOKS[h.name] = h.fn
        missing = [h for h in declared if find_engine(h.name) is None]
        if missing:
            O.engines = O.engines + [hooks.runner(h.name, h.fn, iter_period=h.every, init_run=h.first_step)
                                     for h in missing]
        vtk_output.attach(f"{self.name}_vtk", self.vtk_output)   # also takes out one a checkpoint holds
        self.after_load()

    def begin(self) -> None:
        """Start or resume the run, without advancing it (the module's steps 1-3); ValueError when the checkpoint folder
        holds another run's checkpoint, DamagedCheckpoint (a UserError) when it is damaged. The temporary files that
        writers killed in a checkpoint's write left in the folder are removed first (those of dead processes on this
        machine: :func:`surfindent.io.atomic.remove_leftovers`)."""
        from yade import O
        if self.checkpoint_dir:
            atomic.remove_leftovers(self.checkpoint_dir)
        saved = checkpoint_files.latest(self.checkpoint_dir, self.run_key()) if self.checkpoint_dir else None
        self.setup(resuming=saved is not None)
        if saved is None:
            self.start()
        else:
            checkpoint.load(saved.scene_file)
            self.resumed_from = O.iter
            self.resume(saved)
        self.state.setdefault("last_checkpoint", O.iter)
        self.state.setdefault("wall_s", 0.0)
        now = hdf5.versions()
        if saved is None:
            self.state.update(versions=now, resumes=[])
        else:
            self.state["resumes"].append(
                dict(step=O.iter, git_commit=now["git_commit"], git_uncommitted_changes=now["git_uncommitted_changes"]))
        if self.vtk_output is not None:
            self.vtk_output.start(resumed=saved is not None)
        self.attach()
        if saved is not None:
            for s in self.surfaces():
                s.restore(self.state.get("surfaces", {}).get(s.label, {}))

    def run(self) -> "CheckpointedRun":
        """Start or resume the run (:meth:`begin`) and advance it to its end (the module's doc); returns self.
        ValueError when the checkpoint folder holds another run's checkpoint; RuntimeError past ``max_steps``, or YADE's
        own."""
        from yade import O
        self.begin()
        start_iter, t_start = O.iter, time.time()
        t_last, it_last = t_start, O.iter
        while not self.finished():
            if self.max_steps is not None and O.iter - start_iter > self.max_steps:
                raise RuntimeError(self.stuck())
            self._advance_t0 = time.time()
            try:
                self.advance()
            finally:
                self.state["wall_s"] = self.wall_s()
                self._advance_t0 = None
            if checkpoint.due(self.checkpoint_dir, self.finished(), O.iter, self.state["last_checkpoint"],
                              self.checkpoint_every):
                self._checkpoint()
            now = time.time()
            if self.progress and (now - t_last >= self.progress_every_s or self.finished()):
                seconds = max(now - t_last, 1e-9)
                self.report(dict(iteration=O.iter, steps_per_s=(O.iter - it_last) / seconds,
                                 elapsed_s=now - t_start, seconds=seconds))
                t_last, it_last = now, O.iter
        if self.vtk_output is not None:
            self.vtk_output.write()
        return self

    def provenance(self) -> dict:
        """The versions the run started with and its resumes, for the run file: the arguments of
        :func:`surfindent.io.hdf5.write_results`'s ``provenance``. ``versions`` (dict of str:
        :func:`surfindent.io.hdf5.versions` of the process that started the run; for a run resumed from a checkpoint
        that did not keep them, this process's with ``git_commit`` and ``git_uncommitted_changes`` "unknown") and
        ``resumes`` (list of dicts: step, git_commit, git_uncommitted_changes)."""
        started = self.state.get("versions")
        if started is None:
            started = dict(hdf5.versions(), git_commit="unknown: resumed from a checkpoint that did not keep it",
                           git_uncommitted_changes="unknown")
        return dict(versions=started, resumes=list(self.state.get("resumes", [])))

    def save_final_state(self, folder: str) -> str:
        """Write the finished run's scene and records into ``folder`` as a checkpoint of the run's key, without reading
        it back (so the scene's forces stay those of the last step); returns the scene file's path.

        Another run starts from it (:func:`surfindent.io.checkpoint_files.latest` with this run's key): the shearing
        starts from a crushing's final state. A previous one there is replaced. ``folder`` is made if missing; not the
        run's checkpoint folder (a run started again would resume from its own end)."""
        checkpoint_files.clear(folder)
        records, snapshots = self._checkpoint_contents()
        return checkpoint.write(folder, self.key(), records, snapshots, self.state)

    def _checkpoint_contents(self):
        self.state["surfaces"] = {s.label: s.checkpoint_state() for s in self.surfaces()}
        return self.checkpoint_records()

    def _checkpoint(self):
        from yade import O
        self.state["last_checkpoint"] = O.iter
        records, snapshots = self._checkpoint_contents()
        checkpoint.write_and_reload(self.checkpoint_dir, self.run_key(), records, snapshots, self.state)
        self.attach()
        self._checkpoints_written += 1
        if os.environ.get(KILL_AFTER_CHECKPOINT) == str(self._checkpoints_written):
            os.kill(os.getpid(), signal.SIGKILL)
