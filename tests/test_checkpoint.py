"""checkpoint.due: when a run writes a checkpoint (no YADE needed)."""
from surfindent.dem import checkpoint


def test_a_checkpoint_is_due_after_the_interval_with_a_folder_and_never_once_finished():
    assert not checkpoint.due(None, False, 1000, 0, 10)           # no folder
    assert not checkpoint.due("ckpt", False, 9, 0, 10)            # 9 steps of 10
    assert checkpoint.due("ckpt", False, 10, 0, 10)
    assert checkpoint.due("ckpt", False, 2030, 2000, 20)          # counted from the last one
    assert not checkpoint.due("ckpt", False, 2019, 2000, 20)
    assert not checkpoint.due("ckpt", True, 1000, 0, 10)          # finished: reloading would empty O.forces
