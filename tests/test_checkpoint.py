"""checkpoint.due: when a run writes a checkpoint; checkpoint_files: whose a checkpoint is (no YADE needed)."""
import pytest

from surfindent.dem import checkpoint
from surfindent.io import checkpoint_files


def test_a_checkpoint_is_due_after_the_interval_with_a_folder_and_never_once_finished():
    assert not checkpoint.due(None, False, 1000, 0, 10)           # no folder
    assert not checkpoint.due("ckpt", False, 9, 0, 10)            # 9 steps of 10
    assert checkpoint.due("ckpt", False, 10, 0, 10)
    assert checkpoint.due("ckpt", False, 2030, 2000, 20)          # counted from the last one
    assert not checkpoint.due("ckpt", False, 2019, 2000, 20)
    assert not checkpoint.due("ckpt", True, 1000, 0, 10)          # finished: reloading would empty O.forces


def test_a_checkpoint_of_another_key_is_refused_with_its_own_error_and_corruption_is_not(tmp_path):
    """Callers that translate 'another run' into advice (the shearing's source, the resume check) catch this error
    only: a damaged pointer was reported as a checkpoint of another run."""
    folder = str(tmp_path)
    (tmp_path / checkpoint_files.scene_name(10)).write_bytes(b"scene")
    checkpoint_files.write_records(folder, 10, dict(run="a"), dict(load=[1.0]), {}, {})
    assert checkpoint_files.latest(folder, dict(run="a")).records == dict(load=[1.0])
    with pytest.raises(checkpoint_files.ForeignCheckpoint, match="belongs to another run"):
        checkpoint_files.latest(folder, dict(run="b"))
    with pytest.raises(checkpoint_files.ForeignCheckpoint):
        checkpoint_files.resumable_step(folder, dict(run="b"))
    (tmp_path / checkpoint_files.POINTER).write_text("{not json")
    with pytest.raises(checkpoint_files.DamagedCheckpoint, match="is damaged") as damaged:
        checkpoint_files.latest(folder, dict(run="a"))
    assert not isinstance(damaged.value, checkpoint_files.ForeignCheckpoint)


def test_a_chunk_is_about_a_second_of_steps_and_lands_on_every_checkpoint():
    """run_loop.chunk_steps: Ctrl-C and SIGTERM wait for a chunk's end, so a chunk is about CHUNK_SECONDS at the last
    chunk's pace (it was 2,000 steps whatever their pace); checkpoints stay every `every` steps."""
    from surfindent.dem import run_loop
    assert run_loop.chunk_steps(None, 0, 0, 50_000) == run_loop.FIRST_CHUNK_STEPS
    assert run_loop.chunk_steps(25.0, 1000, 0, 50_000) == int(25 * run_loop.CHUNK_SECONDS)
    assert run_loop.chunk_steps(1e6, 1000, 0, 50_000) == run_loop.CHUNK_STEPS
    assert run_loop.chunk_steps(0.01, 1000, 0, 50_000) == 1
    assert run_loop.chunk_steps(1e6, 49_990, 0, 50_000) == 10               # not past the checkpoint step
    assert run_loop.chunk_steps(1e6, 50_000, 0, 50_000) == run_loop.CHUNK_STEPS   # no folder: no checkpoint came
    step, last, ends = 257_631, 257_631, []
    for pace in [3.0, 700.0, 40.0, 5000.0] * 400:                            # any pace: the same checkpoint steps
        step += run_loop.chunk_steps(pace, step, last, 5_000)
        if step - last >= 5_000:
            ends.append(step - 257_631)
            last = step
    assert ends[:3] == [5_000, 10_000, 15_000] and all(e % 5_000 == 0 for e in ends)


def _vouched(folder):
    """Sign the folder's pointer again over its files as they are (a file cut short before its digest was taken)."""
    p = checkpoint_files.read_pointer(folder)
    checkpoint_files.write_pointer(folder, p["iteration"], p["scene"], p["records"], p["key_hash"])


@pytest.mark.parametrize("how", ["pointer", "records", "scene", "records, vouched", "pointer without its fields"])
def test_a_truncated_checkpoint_is_one_line_saying_it_is_damaged_and_how_to_start_again(tmp_path, how):
    """A truncated checkpoint (latest.json, records, scene) was a traceback on every rerun (JSONDecodeError, KeyError)
    where its digests did not give it away; now every way is DamagedCheckpoint, refused before work by the resume check
    (resumable_step), naming the folder to delete. A scene YADE cannot read: tests/test_command_line.py."""
    folder = str(tmp_path / "run.ckpt")
    (tmp_path / "run.ckpt").mkdir()
    (tmp_path / "run.ckpt" / checkpoint_files.scene_name(10)).write_bytes(bytes(range(256)) * 40)
    checkpoint_files.write_records(folder, 10, dict(run="a"), dict(load=[1.0] * 100), {}, dict(done=False))
    name = {"pointer": checkpoint_files.POINTER, "scene": checkpoint_files.scene_name(10)}.get(how, "records-10.json")
    path = tmp_path / "run.ckpt" / name
    if how == "pointer without its fields":
        fields = dict(iteration=10)
        checkpoint_files.replace_json(str(path), dict(fields, pointer_sha256=checkpoint_files.pointer_digest(fields)))
    else:
        path.write_bytes(path.read_bytes()[:len(path.read_bytes()) // 2])
    if how.endswith("vouched"):
        _vouched(folder)
    for read in (checkpoint_files.latest, checkpoint_files.resumable_step):
        with pytest.raises(checkpoint_files.DamagedCheckpoint) as damaged:
            read(folder, dict(run="a"))
        message = str(damaged.value)
        assert "\n" not in message and f"the checkpoint in {folder} is damaged" in message, message
        assert "delete the folder to start again" in message, message


def test_a_dead_writers_temporary_file_goes_with_the_checkpoint_it_was_writing(tmp_path):
    """SIGKILL during a checkpoint's write left .tmp-<host>-<pid>-*.yade.bin in the .ckpt folder after the resumed run
    ended (the folder stayed, holding it). A finished run's clear removes the temporary files of dead writers on this
    machine with the checkpoint (a resumed run's start does too: tests/test_command_line.py); a living writer's
    stays."""
    import os
    import socket
    import subprocess
    dead = subprocess.Popen(["true"])
    dead.wait()
    folder = tmp_path / "run.ckpt"
    folder.mkdir()
    (folder / checkpoint_files.scene_name(10)).write_bytes(b"scene")
    checkpoint_files.write_records(str(folder), 10, dict(run="a"), {}, {}, {})
    left = folder / f".tmp-{socket.gethostname()}-{dead.pid}-x1y2z3.yade.bin"
    left.write_bytes(b"half a scene")
    checkpoint_files.clear(str(folder))
    assert not folder.exists()
    folder.mkdir()
    living = folder / f".tmp-{socket.gethostname()}-{os.getpid()}-a1b2c3.yade.bin"
    living.write_bytes(b"being written")
    checkpoint_files.clear(str(folder))
    assert living.exists()


def test_a_second_record_of_one_step_replaces_the_first():
    """The record hook and a run's last record (by its control hook) can fall on one step: the shearing's records then
    held that step twice (slip not strictly increasing); the later record now replaces the earlier."""
    from surfindent.dem.run_loop import append_record
    rec = {"iteration": [], "slip": []}
    for it, slip in ((50, 1.0), (100, 2.0), (100, 2.5), (150, 3.0)):
        append_record(rec, dict(iteration=it, slip=slip))
    assert rec == {"iteration": [50, 100, 150], "slip": [1.0, 2.5, 3.0]}
