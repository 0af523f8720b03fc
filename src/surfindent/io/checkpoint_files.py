"""The files of a checkpoint folder, no YADE: the pointer, the records, and who they belong to.

A checkpoint folder holds at most one complete checkpoint, found through ``latest.json``:

    scene-<iteration>.yade.bin   the YADE scene (written by :func:`surfindent.dem.checkpoint.write`)
    records-<iteration>.json     records, snapshots and controller state of the run, and its key
    latest.json                  {"iteration", "scene", "records", "key_hash", "scene_sha256",
                                  "records_sha256", "pointer_sha256"}, replaced last

Every file is written under a temporary name and renamed into place (:mod:`surfindent.io.atomic`), and ``latest.json``
only ever names a complete pair, so a run killed at any moment leaves a usable checkpoint (the previous one or the new
one). Floats go through JSON's exact repr, so a resumed run continues from bit-identical records. The key (the run's
inputs) is checked on resume: a checkpoint of another run is refused, not silently continued. A run's folder is
``<name>.ckpt`` beside its output ``<name>.h5`` unless it is given one (:func:`folder_for`). The pointer holds the
SHA-256 of the scene, of the records and of its own fields: a checkpoint whose files do not match, or cannot be read
(a file cut short, a pointer without its fields), is refused as damaged (:class:`DamagedCheckpoint`, one line naming the
folder to delete), so no flipped bit resumes silently. The temporary files of writers that died in a write (SIGKILL:
``.tmp-<host>-<pid>-*``, :mod:`surfindent.io.atomic`) go with the checkpoint (:func:`clear`) or when a run resumes."""
import glob
import hashlib
import json
import os
import shutil
from dataclasses import dataclass
from typing import Optional

from ..errors import UserError
from . import atomic

POINTER = "latest.json"
POINTER_FIELDS = ("iteration", "scene", "records", "key_hash", "scene_sha256", "records_sha256")


class ForeignCheckpoint(ValueError):
    """A checkpoint folder holds the checkpoint of a run with another key (other inputs or sample, or another YADE or
    plugin version wrote it)."""


class DamagedCheckpoint(UserError):
    """A checkpoint's files do not match the digests of its pointer, or cannot be read."""


def damaged(folder: str, why: str) -> DamagedCheckpoint:
    """The error of a damaged checkpoint in ``folder``: one line, saying ``why`` and how to start again."""
    return DamagedCheckpoint(f"the checkpoint in {folder} is damaged ({why}): delete the folder to start again")


def file_sha256(path: str) -> str:
    """SHA-256 of a file's bytes, in hex."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def pointer_digest(pointer: dict) -> str:
    """SHA-256 of a pointer's fields but its own digest (their JSON, keys sorted), in hex."""
    fields = {k: v for k, v in pointer.items() if k != "pointer_sha256"}
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()


def write_pointer(folder: str, iteration: int, scene: str, records: str, key_hash_: str) -> None:
    """Write the folder's pointer to a complete checkpoint (``scene``, ``records``: file names in ``folder``;
    ``key_hash_``: :func:`key_hash` of the run's key), with the digests of its files and its own."""
    p = dict(iteration=iteration, scene=scene, records=records, key_hash=key_hash_,
             scene_sha256=file_sha256(os.path.join(folder, scene)),
             records_sha256=file_sha256(os.path.join(folder, records)))
    replace_json(os.path.join(folder, POINTER), dict(p, pointer_sha256=pointer_digest(p)))


def read_pointer(folder: str) -> Optional[dict]:
    """The folder's pointer, its own digest checked (None: no checkpoint); DamagedCheckpoint for a pointer that cannot
    be read, does not match its digest (also one written before the pointers carried one) or lacks a field."""
    path = os.path.join(folder, POINTER)
    if not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            p = json.load(f)
        ok = isinstance(p, dict) and p.get("pointer_sha256") == pointer_digest(p)
    except (OSError, ValueError) as e:
        raise damaged(folder, str(e)) from None
    if not ok:
        raise damaged(folder, f"or from an older version: its pointer {POINTER} does not match its SHA-256")
    missing = [k for k in POINTER_FIELDS if k not in p]
    if missing:
        raise damaged(folder, f"its pointer {POINTER} lacks {', '.join(missing)}")
    if not isinstance(p["iteration"], int):
        raise damaged(folder, f"its pointer's step {p['iteration']!r} is no whole number")
    return p


def key_hash(key: dict) -> str:
    """SHA-256 of a run's key (JSON-able; other values are written with ``str``), in hex."""
    return hashlib.sha256(json.dumps(key, sort_keys=True, default=str).encode()).hexdigest()


def replace_json(path: str, data: object) -> None:
    """Write JSON-able ``data`` as JSON to ``path``, atomically."""
    with atomic.replacing(path, suffix=".json") as tmp:
        with open(tmp, "w") as f:
            json.dump(data, f)


def scene_name(iteration: int) -> str:
    """File name of the scene of a checkpoint at this step."""
    return f"scene-{iteration}.yade.bin"


def write_records(folder: str, iteration: int, key: dict, records: dict, snapshots: dict, state: dict) -> None:
    """Complete a checkpoint whose scene file (``scene_name(iteration)``) is written: its records, then the pointer,
    then the older checkpoint's files are removed. ``key``: the run's identity (its inputs), checked on resume;
    ``records``, ``snapshots``, ``state``: JSON-able records of the run, its snapshots and its controller state."""
    scene, recs = scene_name(iteration), f"records-{iteration}.json"
    replace_json(os.path.join(folder, recs), dict(key=key, records=records, snapshots=snapshots, state=state))
    write_pointer(folder, iteration, scene, recs, key_hash(key))
    remove_others(folder, scene, recs)


def remove_others(folder: str, scene: str, records: str) -> None:
    """Remove the folder's checkpoint files but ``scene`` and ``records`` (file names): an older checkpoint's, once
    the pointer names the new one."""
    for old in _checkpoint_files(folder):
        if os.path.basename(old) not in (scene, records):
            os.remove(old)


def _checkpoint_files(folder):
    return glob.glob(os.path.join(folder, "scene-*.yade.bin")) + glob.glob(os.path.join(folder, "records-*.json"))


@dataclass
class Checkpoint:
    """A checkpoint read back: the step, the scene file and the run's Python-side records."""
    iteration: int
    scene_file: str
    records: dict
    snapshots: dict
    state: dict


def latest(folder: str, key: dict) -> Optional[Checkpoint]:
    """The folder's checkpoint, or None if it holds none; ForeignCheckpoint when it belongs to a run with another
    ``key`` (the run's identity, which must be the one it was written with); DamagedCheckpoint when its files do not
    match their digests (:func:`check_files`) or its records cannot be read."""
    p = _pointer(folder, key)
    if p is None:
        return None
    check_files(folder, p)
    try:
        with open(os.path.join(folder, p["records"])) as f:
            data = json.load(f)
        return Checkpoint(p["iteration"], os.path.join(folder, p["scene"]), data["records"], data["snapshots"],
                          data["state"])
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise damaged(folder, f"{p['records']} cannot be read: {type(e).__name__} {e}") from None


def check_files(folder: str, pointer: dict) -> None:
    """Refuse (DamagedCheckpoint) a checkpoint whose scene or records do not match the SHA-256 its pointer holds."""
    for name, digest in ((pointer["records"], pointer["records_sha256"]), (pointer["scene"], pointer["scene_sha256"])):
        try:
            intact = file_sha256(os.path.join(folder, name)) == digest
        except OSError as e:
            raise damaged(folder, str(e)) from None
        if not intact:
            raise damaged(folder, f"{name} does not match its SHA-256")


def _pointer(folder, key):
    p = read_pointer(folder)
    if p is None:
        return None
    if p["key_hash"] != key_hash(key):
        raise ForeignCheckpoint(f"the checkpoint in {folder} belongs to another run (other inputs or sample, another "
                                "--checkpoint-every, or another YADE or plugin version): delete the folder or give "
                                "another checkpoint folder")
    return p


def resumable_step(folder: str, key: dict) -> Optional[int]:
    """The step a run with this key resumes from (None: no checkpoint), checked as :func:`latest` does
    (ForeignCheckpoint for another key, DamagedCheckpoint), so that a run refuses it before any work."""
    saved = latest(folder, key)
    return None if saved is None else saved.iteration


def saved_step(folder: str) -> Optional[int]:
    """The step of the folder's checkpoint, without reading it or checking whose it is; None if the folder holds no
    checkpoint (or an unreadable pointer)."""
    try:
        p = read_pointer(folder)
        return None if p is None else int(p["iteration"])
    except (DamagedCheckpoint, KeyError, TypeError, ValueError):
        return None


def saved_key(folder: str) -> dict:
    """The key a folder's checkpoint was written with (its run's identity), read from its records; empty when the folder
    holds no checkpoint."""
    pointer = read_pointer(folder)
    if pointer is None:
        return {}
    records = pointer["records"]
    with open(os.path.join(folder, records)) as f:
        return json.load(f)["key"]


def copy_latest(folder: str, into: str) -> str:
    """Copy a folder's checkpoint (its pointer, scene and records; not older ones) into the existing, empty folder
    ``into`` and return it, now a checkpoint folder of its own. ``folder`` may be a run going on (it replaces its files
    as it goes): FileNotFoundError when the checkpoint was replaced while it was copied (copy again)."""
    pointer = read_pointer(folder)
    if pointer is None:
        raise FileNotFoundError(os.path.join(folder, POINTER))
    for name in (pointer["scene"], pointer["records"]):
        shutil.copy2(os.path.join(folder, name), into)
    replace_json(os.path.join(into, POINTER), pointer)
    return into


SUFFIX = ".ckpt"      # a checkpoint folder's name ends so


def folder_for(path: str) -> str:
    """The checkpoint folder ``<name>.ckpt`` a run keeps beside its output file ``<name>.h5`` by default."""
    return os.path.splitext(path)[0] + SUFFIX


FINAL_SUFFIX = ".final"      # a run's final state (``--final-state``) is a checkpoint folder of this name beside it


def final_state_folder(run_file: str) -> str:
    """Where a run writes its final state (``--final-state``) and the shearing reads it: beside the run's HDF5 file,
    ``<run file without .h5>.final``."""
    return os.path.splitext(run_file)[0] + FINAL_SUFFIX


def unfinished(folder: str) -> list:
    """The checkpoint folders (``*.ckpt``) in a folder that hold a checkpoint, runs never finished: ``(checkpoint
    folder, step)``, sorted by name."""
    found = ((path, saved_step(path)) for path in sorted(glob.glob(os.path.join(folder, "*" + SUFFIX))))
    return [(path, step) for path, step in found if step is not None]


def clear(folder: str) -> None:
    """Remove a finished run's checkpoint files and the temporary files of dead writers on this machine
    (:func:`surfindent.io.atomic.remove_leftovers`; the folder stays if it holds anything else)."""
    atomic.remove_leftovers(folder)
    for name in _checkpoint_files(folder) + [os.path.join(folder, POINTER)]:
        if os.path.exists(name):
            os.remove(name)
    try:
        os.rmdir(folder)
    except OSError:
        pass
