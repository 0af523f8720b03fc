"""tools/park_checkpoints.py keeps a sweep's checkpoints in the repository across machines: parked and put back, a
checkpoint is the same bytes and resumes (its digests hold); a finished run's parked copy goes and is not put back; a
newer checkpoint in place is not replaced; a damaged parked copy is refused in one line. No YADE: the scene is a file
of random bytes."""
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from surfindent.io import checkpoint_files
from surfindent.io.hdf5 import write_results

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.path.join(ROOT, "tools", "park_checkpoints.py")
KEY = {"what": "crushing", "seed": 1}


def _checkpoint(folder, step, seed):
    """A checkpoint folder at ``step`` whose scene is 200 kB of random bytes."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, checkpoint_files.scene_name(step)), "wb") as f:
        f.write(np.random.default_rng(seed).bytes(200_000))
    checkpoint_files.write_records(folder, step, KEY, {"t": [0.0, 1.5e-9]}, {}, {"phase": "approach"})


def _tool(*args):
    return subprocess.run([sys.executable, TOOL, *map(str, args)], capture_output=True, text=True)


def _bytes(folder):
    return {n: open(os.path.join(folder, n), "rb").read() for n in sorted(os.listdir(folder))}


def test_a_parked_checkpoint_comes_back_the_same_and_resumes(tmp_path):
    out, parked = tmp_path / "out", tmp_path / "parked"
    _checkpoint(out / "A.ckpt", 50_000, 1)
    _checkpoint(out / "B.ckpt", 50_000, 2)
    _checkpoint(out / "B.ckpt", 100_000, 3)         # B's newer checkpoint replaces its first
    before = {n: _bytes(out / n) for n in ("A.ckpt", "B.ckpt")}
    done = _tool("park", out, "--parked", parked)
    assert done.returncode == 0, done.stderr
    assert "A.ckpt: step 50,000 parked" in done.stdout and "B.ckpt: step 100,000 parked" in done.stdout
    assert sorted(os.listdir(parked / "B.ckpt")) == ["latest.json", "records-100000.json.xz",
                                                     "scene-100000.yade.bin.xz"]
    shutil.rmtree(out)                               # a new machine: no out/
    back = _tool("unpark", out, "--parked", parked)
    assert back.returncode == 0, back.stderr
    assert {n: _bytes(out / n) for n in ("A.ckpt", "B.ckpt")} == before
    saved = checkpoint_files.latest(str(out / "B.ckpt"), KEY)
    assert saved.iteration == 100_000 and saved.state == {"phase": "approach"}


def test_a_finished_run_leaves_the_parking_and_a_newer_checkpoint_stays(tmp_path):
    out, parked = tmp_path / "out", tmp_path / "parked"
    _checkpoint(out / "A.ckpt", 50_000, 1)
    _checkpoint(out / "B.ckpt", 50_000, 2)
    assert _tool("park", out, "--parked", parked).returncode == 0
    checkpoint_files.clear(str(out / "A.ckpt"))      # A finished: its file complete, its checkpoint gone
    write_results(str(out / "A.h5"), {"x": [1.0]}, inputs={})
    _checkpoint(out / "B.ckpt", 100_000, 3)          # B went on
    newer = _bytes(out / "B.ckpt")
    back = _tool("unpark", out, "--parked", parked)
    assert back.returncode == 0 and "B.ckpt: " in back.stdout and "left as it is" in back.stdout
    assert "A.ckpt: " in back.stdout and "the run finished" in back.stdout and not (out / "A.ckpt").exists()
    assert _bytes(out / "B.ckpt") == newer
    again = _tool("park", out, "--parked", parked)
    assert "A.ckpt: no checkpoint" in again.stdout and not (parked / "A.ckpt").exists()
    assert checkpoint_files.read_pointer(str(parked / "B.ckpt"))["iteration"] == 100_000


def test_a_damaged_parked_checkpoint_is_refused_in_one_line(tmp_path):
    out, parked = tmp_path / "out", tmp_path / "parked"
    _checkpoint(out / "A.ckpt", 50_000, 1)
    assert _tool("park", out, "--parked", parked).returncode == 0
    shutil.rmtree(out)
    xz = parked / "A.ckpt" / "scene-50000.yade.bin.xz"
    import lzma
    raw = bytearray(lzma.decompress(xz.read_bytes()))
    raw[1234] ^= 0x10
    xz.write_bytes(lzma.compress(bytes(raw)))
    back = _tool("unpark", out, "--parked", parked)
    assert back.returncode == 1 and len(back.stderr.strip().splitlines()) == 1
    assert "damaged" in back.stderr and "scene-50000.yade.bin does not match its SHA-256" in back.stderr
    assert checkpoint_files.saved_step(str(out / "A.ckpt")) is None     # no pointer put back beside a bad scene


def test_a_run_that_finishes_while_it_is_parked_is_left_out(tmp_path, monkeypatch):
    """Its checkpoint cleared between the listing and the copy: no copy, no error, its old parked copy removed."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("park_checkpoints", TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    out, parked = tmp_path / "out", tmp_path / "parked"
    _checkpoint(out / "A.ckpt", 50_000, 1)
    assert _tool("park", out, "--parked", parked).returncode == 0
    listed = checkpoint_files.unfinished(str(out))
    checkpoint_files.clear(str(out / "A.ckpt"))
    monkeypatch.setattr(tool.checkpoint_files, "unfinished", lambda folder: listed)
    lines = tool.park(str(out), str(parked))
    assert len(lines) == 1 and "A.ckpt: no checkpoint" in lines[0] and not (parked / "A.ckpt").exists()


def test_the_parked_checkpoints_are_not_ignored_by_git():
    """The parked checkpoints are there to be committed, but the checkout's .gitignore left out every ``*.ckpt/``
    folder (a run's checkpoints in out/), so ``git add data/parked/crushing`` added nothing and a session's parked
    checkpoints never reached the repository. The parking's folders are ignored no longer; a run's still are."""
    if shutil.which("git") is None or not os.path.isdir(os.path.join(ROOT, ".git")):
        pytest.skip("not a git checkout")
    parked = ["data/parked/crushing/GB_full_H2.5_wet.ckpt/latest.json",
              "data/parked/crushing/GB_full_H2.5_wet.ckpt/scene-850000.yade.bin.xz"]
    run = "runs/GB_full_H2.5_wet.ckpt/latest.json"          # a run's checkpoint outside out/
    ignored = subprocess.run(["git", "check-ignore", "--no-index", *parked, run], cwd=ROOT, capture_output=True,
                             text=True)
    assert ignored.stdout.split() == [run], ignored
