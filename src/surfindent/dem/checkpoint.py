"""Checkpoints of a long YADE run: the scene (``O.save``) plus the Python-side records.

A checkpoint folder holds at most one complete checkpoint, found through ``latest.json``:

    scene-<iteration>.yade.bin   the YADE scene (bodies, interactions, engines and their state)
    records-<iteration>.json     records, snapshots and controller state of the run, and its key
    latest.json                  {"iteration", "scene", "records", "key_hash"}, replaced last

Every file is written under a temporary name and renamed into place, and ``latest.json``
only ever names a complete pair, so a run killed at any moment leaves a usable checkpoint
(the previous one, or the new one). Floats go through JSON's exact repr, so a resumed run
continues from bit-identical records. The key (the run's inputs) is checked on resume: a
checkpoint of another run is refused, not silently continued.

A scene read back by ``O.load`` is not bit-identical in its behaviour to the one that was
saved (the collider starts afresh and may order the interactions differently, so forces
are summed in another order: differences of 1e-7 appear within 50 steps). The runner
therefore reads every checkpoint back right after writing it, so an uninterrupted run and
a resumed one go through the same states and give the same curves bit for bit.

The steps at which a run was read back are thus part of what made its result: the
granular dynamics amplify the reordering, so the same run checkpointed every 700 instead
of every 1,000 steps ends 0.4 % apart in I_V and 0.03 % in force (small plastic
compression, 5,020 steps; two threads instead of one: 0.02 % and 0.16 %). ``write_and_reload``
appends each of them to ``state["reload_steps"]``, which the scenarios store in their
output (``checkpoint_reload_steps``).
"""
import contextlib
import glob
import hashlib
import json
import os
import shutil
import signal
import threading
from dataclasses import dataclass
from typing import Iterator

from ..io import atomic

POINTER = "latest.json"


def scene_layout() -> dict:
    """What a scene file's binary layout depends on, for checkpoint keys.

    A YADE binary scene stores attributes by position, not by name: a scene saved by a
    plugin with other attributes would be read back wrong, not refused. A checkpoint whose
    key holds this is refused instead when the plugin's attributes changed.

    Returns
    -------
    dict
        YADE's version and the SurfaceIndentationEngine's attribute names ("no plugin" if
        it is not loaded).
    """
    import yade.config
    import yade.wrapper
    engine = getattr(yade.wrapper, "SurfaceIndentationEngine", None)
    return dict(yade=yade.config.version, engine_attributes=sorted(engine().dict()) if engine else "no plugin")


def key_hash(key: dict) -> str:
    """SHA-256 of a run's key.

    Parameters
    ----------
    key : dict
        JSON-able (other values are written with ``str``).

    Returns
    -------
    str
        Hex digest.
    """
    return hashlib.sha256(json.dumps(key, sort_keys=True, default=str).encode()).hexdigest()


def _replace_json(path, data):
    with atomic.replacing(path, suffix=".json") as tmp:
        with open(tmp, "w") as f:
            json.dump(data, f)


def write(folder: str, key: dict, records: dict, snapshots: dict, state: dict) -> str:
    """Save YADE's current scene and the run's records as the folder's checkpoint.

    Parameters
    ----------
    folder : str
        The checkpoint folder (made if missing).
    key : dict
        The run's identity (its inputs), checked on resume.
    records, snapshots, state : dict
        JSON-able records of the run, its snapshots and its controller state.

    Returns
    -------
    str
        Path of the scene file.
    """
    from yade import O
    os.makedirs(folder, exist_ok=True)
    it = O.iter
    scene = f"scene-{it}.yade.bin"
    recs = f"records-{it}.json"
    with atomic.replacing(os.path.join(folder, scene), suffix=".yade.bin") as tmp:
        O.save(tmp)
    _replace_json(os.path.join(folder, recs), dict(key=key, records=records, snapshots=snapshots, state=state))
    _replace_json(os.path.join(folder, POINTER), dict(iteration=it, scene=scene, records=recs,
                                                      key_hash=key_hash(key)))
    for old in glob.glob(os.path.join(folder, "scene-*.yade.bin")) + glob.glob(os.path.join(folder, "records-*.json")):
        if os.path.basename(old) not in (scene, recs):
            os.remove(old)
    return os.path.join(folder, scene)


def check_interval(every) -> int:
    """A checkpoint interval a run can advance by: a whole number of steps >= 1.

    The scenarios advance in chunks of at most ``every`` steps, and YADE's ``O.run(0)``
    has no end: 0 would run to the end in one go, without progress lines, checkpoints or
    the step limit.

    Parameters
    ----------
    every : int
        [steps].

    Returns
    -------
    int

    Raises
    ------
    ValueError
        If ``every`` is not a whole number >= 1.
    """
    if int(every) != every or every < 1:
        raise ValueError(f"checkpoint_every must be a whole number of steps >= 1, not {every!r}")
    return int(every)


def due(folder: str, finished: bool, iteration: int, last: int, every: int) -> bool:
    """Whether a run writes a checkpoint now.

    Only with a folder, at least ``every`` steps after the last one, and never once the run
    is finished: :func:`write_and_reload` reads the scene back, which empties YADE's
    ``O.forces``, so a run whose last step fell on a checkpoint step would report the
    forces of that step as 0 (the sample preparation's ``plane_force`` did).

    Parameters
    ----------
    folder : str or None
        The run's checkpoint folder; None: no checkpoints.
    finished : bool
        The run has done its last step.
    iteration, last, every : int
        The current step, the step of the last checkpoint (or of the start), the interval
        [steps].

    Returns
    -------
    bool
    """
    return bool(folder) and not finished and iteration - last >= every


def write_and_reload(folder: str, key: dict, records: dict, snapshots: dict, state: dict) -> None:
    """:func:`write`, then read the scene straight back with ``O.load``.

    The run then goes on from exactly what a resumed run would read (see the module's
    note); the step is appended to ``state["reload_steps"]``. Python objects that referred
    to the old scene's engines or bodies must be fetched again.

    Parameters
    ----------
    folder, key, records, snapshots, state
        As :func:`write`.
    """
    from yade import O
    state.setdefault("reload_steps", []).append(O.iter)
    with ctrl_c_deferred():
        load(write(folder, key, records, snapshots, state))


@contextlib.contextmanager
def ctrl_c_deferred() -> Iterator[None]:
    """Context manager: Ctrl-C (SIGINT) inside the block takes effect when it ends.

    ``O.save`` and ``O.load`` run Python code from YADE's C++ (the labelled engines): a
    KeyboardInterrupt raised there is printed by YADE as a traceback and comes back as a
    RuntimeError. Deferred, it is raised as a plain KeyboardInterrupt right after the block,
    with the scene whole. Outside the main thread (where signals cannot be handled), and in
    a process that ignores SIGINT (started in the background by a shell without job
    control, or by ``nohup``: Ctrl-C at the terminal is not meant for it), the block runs
    as it is.

    Yields
    ------
    None
    """
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        yield
        return
    caught = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if caught:
        raise KeyboardInterrupt


def load(scene_file: str) -> None:
    """``O.load`` of a checkpoint's scene, Ctrl-C deferred (:func:`ctrl_c_deferred`).

    Parameters
    ----------
    scene_file : str
    """
    from yade import O
    with ctrl_c_deferred():
        O.load(scene_file)


@dataclass
class Checkpoint:
    """A checkpoint read back: the step, the scene file and the run's Python-side records."""
    iteration: int
    scene_file: str
    records: dict
    snapshots: dict
    state: dict


def latest(folder: str, key: dict) -> Checkpoint:
    """The folder's checkpoint.

    Parameters
    ----------
    folder : str
    key : dict
        The run's identity; must be the one the checkpoint was written with.

    Returns
    -------
    Checkpoint or None
        None if the folder holds none.

    Raises
    ------
    ValueError
        When the checkpoint belongs to a run with another key.
    """
    p = _pointer(folder, key)
    if p is None:
        return None
    with open(os.path.join(folder, p["records"])) as f:
        data = json.load(f)
    return Checkpoint(p["iteration"], os.path.join(folder, p["scene"]), data["records"], data["snapshots"],
                      data["state"])


def _pointer(folder, key):
    pointer = os.path.join(folder, POINTER)
    if not os.path.isfile(pointer):
        return None
    with open(pointer) as f:
        p = json.load(f)
    if p["key_hash"] != key_hash(key):
        raise ValueError(f"the checkpoint in {folder} belongs to another run (other inputs or sample, or another "
                         "YADE or plugin version): delete the folder or give another checkpoint folder")
    return p


def resumable_step(folder: str, key: dict) -> int:
    """The step a run with this key resumes from, checked as :func:`latest` does, without reading the records.

    Parameters
    ----------
    folder : str
    key : dict

    Returns
    -------
    int or None
        None if the folder holds no checkpoint.

    Raises
    ------
    ValueError
        When the checkpoint belongs to a run with another key.
    """
    p = _pointer(folder, key)
    return None if p is None else int(p["iteration"])


def saved_step(folder: str) -> int:
    """The step of the folder's checkpoint, without reading it or checking whose it is.

    Parameters
    ----------
    folder : str

    Returns
    -------
    int or None
        None if the folder holds no checkpoint (or an unreadable pointer).
    """
    try:
        with open(os.path.join(folder, POINTER)) as f:
            return int(json.load(f)["iteration"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def copy_latest(folder: str, into: str) -> str:
    """Copy a folder's checkpoint (its pointer, scene and records; not older ones) into ``into``.

    Parameters
    ----------
    folder : str
        A checkpoint folder, possibly of a run going on (it replaces its files as it goes).
    into : str
        An existing folder, empty.

    Returns
    -------
    str
        ``into``, now a checkpoint folder of its own.

    Raises
    ------
    FileNotFoundError
        When the checkpoint was replaced while it was copied (copy again).
    """
    with open(os.path.join(folder, POINTER)) as f:
        pointer = json.load(f)
    for name in (pointer["scene"], pointer["records"]):
        shutil.copy2(os.path.join(folder, name), into)
    _replace_json(os.path.join(into, POINTER), pointer)
    return into


def unfinished(folder: str) -> list:
    """The checkpoint folders (``*.ckpt``) in a folder that hold a checkpoint: runs never finished.

    Parameters
    ----------
    folder : str

    Returns
    -------
    list of (str, int)
        ``(checkpoint folder, step)``, sorted by name.
    """
    found = ((path, saved_step(path)) for path in sorted(glob.glob(os.path.join(folder, "*.ckpt"))))
    return [(path, step) for path, step in found if step is not None]


def clear(folder: str) -> None:
    """Remove a finished run's checkpoint files (the folder stays if it holds anything else).

    Parameters
    ----------
    folder : str
    """
    names = glob.glob(os.path.join(folder, "scene-*.yade.bin")) + glob.glob(os.path.join(folder, "records-*.json"))
    for name in names + [os.path.join(folder, POINTER)]:
        if os.path.exists(name):
            os.remove(name)
    try:
        os.rmdir(folder)
    except OSError:
        pass
