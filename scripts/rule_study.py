#!/usr/bin/python3
"""The adapted and the original flow rule side by side: Fig. 6, oblique impact, scratching.

    scripts/rule_study.py run [--tables fig6 oblique scratch] [--out-dir DIR]
    scripts/rule_study.py figures [--out-dir DIR]

Options: --help. The command: surfindent.cli.rule_study.
"""
import os
import runpy
import sys

runpy.run_path(os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "_run.py"),
               init_globals={"command": "rule_study"})
