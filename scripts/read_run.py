#!/usr/bin/python3
"""Summary of one mps2d run: the command line of the mps2d package's reader
(python/mps2d/io.py), kept here so that it runs from a checkout without
installing the package.

    read_run.py RUN                    run attributes, series, snapshot times
    read_run.py RUN --snapshot K       summary of snapshot K (negative K counts
                                       from the end: -1 is the last one)
    read_run.py RUN --attribute scene  print one root attribute in full

RUN is the run folder, its STEM.h5 or its STEM_series.csv. From Python,
install the package (see python/pyproject.toml) and `import mps2d`.
"""
import os
import sys

try:
    import mps2d.io as _io
except ImportError:  # not installed: the package next to this script
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))
    import mps2d.io as _io

# The old module-level API (import read_run; read_run.load_series(...)).
from mps2d.io import (load_series, load_snapshot, read_attributes, series_columns, snapshot_count,  # noqa: E402
                      snapshot_times)

__all__ = ["load_series", "load_snapshot", "read_attributes", "series_columns", "snapshot_count", "snapshot_times"]

if __name__ == "__main__":
    sys.exit(_io.main(prog="read_run.py"))
