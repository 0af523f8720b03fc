"""Probe of what the early indents change (docs/validation.md, "The onset of indentation"): the 0.8 mm bench crushing
of tools/wet_bond_probe.py whose plates stay rigid (they never yield) until the share of fragments below the breakage
limit, by number, reaches SHARE or the hold begins, and from then on have the inputs' hardness. Writes the run file
and prints, as one JSON line, when the plates became indentable and the run's measures.

Usage (Debian's python3; 34 min on a core shared with two other runs)::

    OMP_NUM_THREADS=1 /usr/bin/python3 tools/onset_probe.py SAND wet|dry SEED SHARE OUT.h5
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))

from surfindent.dem.locate import ensure_importable  # noqa: E402

ensure_importable(os.environ.get("SURFINDENT_YADE_PREFIX"))

from surfindent.dem.run_loop import Hook  # noqa: E402
from surfindent.io.hdf5 import write_run  # noqa: E402
from surfindent.scenarios import crushing  # noqa: E402
from surfindent.scenarios.crushing_scene import RIGID_HARDNESS  # noqa: E402
from wet_bond_probe import BENCH, KEYS  # noqa: E402

CHECK_RECORDS = 10          # the share is counted every this many records


class RigidUntil(crushing.Crushing):
    """A crushing whose plates are rigid until ``share`` of the fragments (by number) are below the limit or the
    hold begins; ``state["indentable"]``: the step, share [-], load [N] and fragments then."""
    share = 0.95

    def start(self):
        super().start()
        self.state["indentable"] = None
        for plate in self.surfaces():
            plate.engine.hardness = RIGID_HARDNESS

    def hooks(self):
        every = self.inputs.steps(CHECK_RECORDS * self.inputs.record_every)
        return super().hooks() + [Hook("onset_probe", self._soften, every)]

    def _soften(self):
        from yade import O
        if self.state["indentable"] is not None or self.state["phase"] == "unload":
            return
        self.sc.grain_bonds.update()
        sizes, _ = self.fragment_diameters()
        share = float(np.mean(sizes < self.inputs.d_limit))
        if share >= self.share or self.state["phase"] == "hold":
            for plate in self.surfaces():
                plate.engine.hardness = self.inputs.hardness
            self.state["indentable"] = dict(iteration=O.iter, share=share, load=self.load(), fragments=len(sizes))


def main(argv):
    sand, cond, seed, share, out = argv[:5]
    RigidUntil.share = float(share)
    inputs = crushing.CrushingInputs(sand=sand, wet=cond == "wet", seed=int(seed), **BENCH)
    run = RigidUntil(inputs).run()
    result = run.result()
    write_run(out, result)
    print(json.dumps(dict(name=os.path.basename(out)[:-3], indentable=run.state["indentable"],
                          **{k: result.scalars.get(k) for k in KEYS}), default=float))


if __name__ == "__main__":
    main(sys.argv[1:])
