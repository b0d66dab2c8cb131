"""python3 -m mps2d RUN: the run's summary (mps2d.io's command line)."""
import sys

from .io import main

sys.exit(main(prog="python3 -m mps2d"))
