"""Folders of the checkout the package runs from (it runs from ``src/``, not installed).

REPO the checkout; DATA its committed inputs and results (``data/``); OUT the default
folder of new results (``out/``, not committed; ``$SURFINDENT_OUT`` when set).
"""
import os

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(REPO, "data")
RESULTS = os.path.join(DATA, "results")
SAMPLES = os.path.join(DATA, "samples")
OUT = os.environ.get("SURFINDENT_OUT") or os.path.join(REPO, "out")
