"""Keep a long sweep's checkpoints in the repository, so that its runs resume on a new machine.

A session's processes end with it, and its next session may start on a new machine, a fresh clone without ``out/``:
the checkpoints of runs lasting several sessions (the full crushings, 6-15 h each) would be lost with it. Before a
session ends::

    /usr/bin/python3 tools/park_checkpoints.py park out/crushing        # then commit data/parked/crushing

copies the newest checkpoint of every unfinished run in ``out/crushing`` (its ``<name>.ckpt`` folder: pointer, records,
scene, checked against the pointer's SHA-256 digests) into ``data/parked/crushing/<name>.ckpt/``, the scene and records
xz-compressed (a full GB crushing's 12.3 MB scene at its start: 3.6 MB), replacing what was parked of that run before.
On the next machine, after the set-up::

    /usr/bin/python3 tools/park_checkpoints.py unpark out/crushing      # then the sweep's own command

puts each parked checkpoint back into ``out/crushing/<name>.ckpt`` unless that folder holds one of the same or a later
step or the run's file ``<name>.h5`` is complete, decompressed and checked against the same digests, so the sweep
resumes the runs from it. Once a run is finished, ``park`` removes its parked copy (the folder holds no checkpoint any
more); commit that too. A checkpoint's key names the YADE version and the scene's layout, so one parked on Debian 12
resumes on Debian 12 only (on Debian 13 the run refuses it in one line: delete it there to start again). Each park adds
the parked files' size to the repository's history: park at a session's end, not at every checkpoint.

Prints a line per run; exits 1 with one line when a checkpoint is damaged (its digests do not match) or the folder is
missing."""
import glob
import lzma
import os
import shutil
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))

from surfindent.errors import UserError  # noqa: E402
from surfindent.io import atomic, checkpoint_files  # noqa: E402
from surfindent.io.hdf5 import is_complete  # noqa: E402
from surfindent.paths import REPO  # noqa: E402

PARKED = os.path.join(REPO, "data", "parked")      # data/parked/<out folder's name>/<name>.ckpt/
XZ = ".xz"


def parked_folder(out: str) -> str:
    """Where the checkpoints of the runs in the output folder ``out`` are parked: ``data/parked/<out's name>``."""
    return os.path.join(PARKED, os.path.basename(os.path.normpath(out)))


def _copy(src: str, dst: str, compress: bool) -> None:
    """Copy one file, compressing it with xz (``compress``) or decompressing it, atomically."""
    with atomic.replacing(dst) as tmp:
        with (open if compress else lzma.open)(src, "rb") as fin, (lzma.open if compress else open)(tmp, "wb") as fout:
            shutil.copyfileobj(fin, fout, 1 << 20)


def _step(folder: str):
    """The step of a folder's checkpoint, its digests checked (None: none there); DamagedCheckpoint otherwise."""
    pointer = checkpoint_files.read_pointer(folder)
    if pointer is None:
        return None
    checkpoint_files.check_files(folder, pointer)
    return pointer["iteration"]


def _park_one(folder: str, pointer: dict, into: str) -> None:
    """Park the checkpoint ``pointer`` of the checkpoint folder ``folder`` into ``into``, replacing what is there."""
    checkpoint_files.check_files(folder, pointer)
    os.makedirs(into, exist_ok=True)
    for f in (pointer["scene"], pointer["records"]):
        _copy(os.path.join(folder, f), os.path.join(into, f + XZ), compress=True)
    checkpoint_files.replace_json(os.path.join(into, checkpoint_files.POINTER), pointer)
    for old in glob.glob(os.path.join(into, "*" + XZ)):
        if os.path.basename(old) not in (pointer["scene"] + XZ, pointer["records"] + XZ):
            os.remove(old)


def park(out: str, parked: str) -> list:
    """Park the newest checkpoint of every unfinished run in ``out`` into ``parked`` and remove the parked copies of
    runs that hold no checkpoint in ``out`` any more (finished); returns the lines to print."""
    if not os.path.isdir(out):
        raise UserError(f"{out} is no folder")
    lines = []
    running = set()
    for folder, _ in checkpoint_files.unfinished(out):
        name = os.path.basename(folder)
        into = os.path.join(parked, name)
        for attempt in range(3):        # a run going on may replace its checkpoint while it is copied
            pointer = checkpoint_files.read_pointer(folder)
            if pointer is None:         # the run finished meanwhile (its checkpoint cleared)
                break
            try:
                _park_one(folder, pointer, into)
                break
            except (OSError, checkpoint_files.DamagedCheckpoint) as e:
                if attempt == 2 or checkpoint_files.read_pointer(folder) == pointer:     # not replaced meanwhile
                    raise checkpoint_files.damaged(folder, str(e)) from None
        if pointer is None:
            continue
        size = sum(os.path.getsize(f) for f in glob.glob(os.path.join(into, "*")))
        running.add(name)
        lines.append(f"{name}: step {pointer['iteration']:,} parked in {into} ({size / 1e6:.1f} MB)")
    for into in sorted(glob.glob(os.path.join(parked, "*" + checkpoint_files.SUFFIX))):
        name = os.path.basename(into)
        if name not in running:
            shutil.rmtree(into)
            lines.append(f"{name}: no checkpoint in {out} any more (finished or removed): its parked copy removed")
    return lines or [f"no unfinished run in {out}: nothing parked"]


def unpark(out: str, parked: str) -> list:
    """Put every checkpoint parked in ``parked`` back into ``out`` where that run's folder holds none of the same or a
    later step and its file is not complete; returns the lines to print."""
    if not os.path.isdir(parked):
        raise UserError(f"nothing parked: {parked} is no folder")
    lines = []
    for into in sorted(glob.glob(os.path.join(parked, "*" + checkpoint_files.SUFFIX))):
        name = os.path.basename(into)
        pointer = checkpoint_files.read_pointer(into)
        folder = os.path.join(out, name)
        result = os.path.splitext(folder)[0] + ".h5"
        if os.path.exists(result) and is_complete(result):
            lines.append(f"{name}: {result} is complete (the run finished): not put back")
            continue
        have = _step(folder) if os.path.isdir(folder) else None
        if have is not None and have >= pointer["iteration"]:
            lines.append(f"{name}: {folder} holds step {have:,}, parked step {pointer['iteration']:,}: left as it is")
            continue
        os.makedirs(folder, exist_ok=True)
        for f in (pointer["scene"], pointer["records"]):
            _copy(os.path.join(into, f + XZ), os.path.join(folder, f), compress=False)
        checkpoint_files.check_files(folder, pointer)
        checkpoint_files.replace_json(os.path.join(folder, checkpoint_files.POINTER), pointer)
        checkpoint_files.remove_others(folder, pointer["scene"], pointer["records"])
        lines.append(f"{name}: step {pointer['iteration']:,} put back into {folder}")
    return lines or [f"nothing parked in {parked}"]


def main(argv: list) -> int:
    """``park OUT`` or ``unpark OUT`` (``--parked DIR``: another parking folder than data/parked/<OUT's name>)."""
    if len(argv) not in (2, 4) or argv[0] not in ("park", "unpark") or (len(argv) == 4 and argv[2] != "--parked"):
        print("usage: park_checkpoints.py park|unpark OUT [--parked DIR]", file=sys.stderr)
        return 2
    out = argv[1]
    parked = argv[3] if len(argv) == 4 else parked_folder(out)
    try:
        for line in (park if argv[0] == "park" else unpark)(out, parked):
            print(line, flush=True)
    except UserError as e:
        print(f"park_checkpoints.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
