#!/usr/bin/python3
"""Eight short impact runs swept with one and with two dask workers.

    python3 scripts/bench_sweep.py [--workers N]

Last line: workers=2 speedup=... efficiency=... overhead_s_per_run=...
Options: --help. The command: surfindent.cli.bench_sweep.
"""
import os
import runpy
import sys

runpy.run_path(os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "_run.py"),
               init_globals={"command": "bench_sweep"})
