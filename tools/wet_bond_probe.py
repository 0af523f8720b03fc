"""Probe of the wet bonds' strength (docs/validation.md, "The defaults, and the wet bonds' strength"): one crushing
of the 0.8 mm bench (an agglomerate grain of 0.8 mm on 3 mm plates of H 2.5 GPa, 900 MPa over them, today's defaults)
with the unloading test (lift 0.1 mm), or of the small preset; writes the run file and prints its measures as one
JSON line.

Usage (Debian's python3; one bench run took 11-18 min on one core)::

    OMP_NUM_THREADS=1 /usr/bin/python3 tools/wet_bond_probe.py SAND wet|dry SEED COHESION_MPa OUT.h5 [bench|small]
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))

from surfindent.dem.locate import ensure_importable  # noqa: E402

ensure_importable(os.environ.get("SURFINDENT_YADE_PREFIX"))

from surfindent.io.hdf5 import write_run  # noqa: E402
from surfindent.scenarios import crushing  # noqa: E402

KEYS = ("energy_residual_share", "spread_r90", "off_plates_mass_share", "cluster_length", "max_depth_bottom",
        "fragments", "d10", "d50", "d90", "cluster_solid_fraction", "onset_share_below_limit", "onset_load",
        "cluster_after_unload_share", "unload_rest_speed", "steps", "wall_time_s", "iv_bottom", "plates_touch")
BENCH = dict(grain_diameter=0.8e-3, plate_size=3e-3, unload_lift=0.1e-3)    # the bench: a 0.8 mm grain, 3 mm plates


def main(argv):
    sand, cond, seed, cohesion, out = argv[:5]
    case = argv[5] if len(argv) > 5 else "bench"
    size = BENCH if case == "bench" else dict(preset="small", hold_steps=2000)
    inputs = crushing.CrushingInputs(sand=sand, wet=cond == "wet", seed=int(seed), cohesion=float(cohesion) * 1e6,
                                     **size)
    result = crushing.Crushing(inputs).run().result()
    write_run(out, result)
    print(json.dumps(dict(name=os.path.basename(out)[:-3], cohesion_MPa=float(cohesion),
                          **{k: result.scalars.get(k) for k in KEYS}), default=float))


if __name__ == "__main__":
    main(sys.argv[1:])
