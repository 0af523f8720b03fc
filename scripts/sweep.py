#!/usr/bin/python3
"""A table of scenario runs on dask.distributed, locally or on a cluster (resumable).

    python3 scripts/sweep.py TABLE --scenario impact|compression|calibration|crushing --out DIR
        [--jobs N | --scheduler ADDRESS]

Options: --help. The command: surfindent.cli.sweep.
"""
import os
import runpy
import sys

runpy.run_path(os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "_run.py"),
               init_globals={"command": "sweep"})
