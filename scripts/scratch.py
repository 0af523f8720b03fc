#!/usr/bin/python3
"""A steel sphere pressed with a constant load and dragged along the surface (scratching).

    scripts/scratch.py [--load N] [--scratch-speed M/S] [--length MM] [--radius MM]
                          [--hardness GPA] [--rule adapted|original] [--out FILE.h5] [--plot FILE.png]

Options: --help. The command: surfindent.cli.scratch.
"""
import os
import runpy
import sys

runpy.run_path(os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "_run.py"),
               init_globals={"command": "scratch"})
