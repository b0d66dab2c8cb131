"""mps2d: readers and plots for the output of the mps2d solver.

    import mps2d
    s = mps2d.load_series("out/tank")            # {"time": array, "barge_theta": array, ...}
    snap = mps2d.load_snapshot("out/tank", -1)    # last snapshot: position, pressure, kind, ...
    t = mps2d.snapshot_times("out/tank")
    run = mps2d.load_run("out/tank")              # run["bodies"]["barge"]["theta"], run["gauges"], ...
    mps2d.plot_run("out/tank")                    # PNGs of every series group, returns their paths

Every reader takes a run folder, its STEM.h5 or its STEM_series.csv.
"""
from .io import (BODY_COLUMNS, KIND_NAMES, RUN_COLUMNS, RunFiles, RunNotFound, find_run, load_run,  # noqa: F401
                 load_series, load_snapshot, nearest_snapshot, read_attributes, section_names, series_columns,
                 snapshot_count, snapshot_times, split_series)

__version__ = "0.1.0"


def plot_run(rundir, outdir=None, stem=None):
    """Plots one run (mps2d.plot.plot_run); imports matplotlib only when called."""
    from .plot import plot_run as _plot_run
    return _plot_run(rundir, outdir=outdir, stem=stem)


__all__ = ["find_run", "load_series", "load_snapshot", "snapshot_times", "snapshot_count", "nearest_snapshot",
           "read_attributes", "section_names", "series_columns", "split_series", "load_run", "plot_run",
           "RunFiles", "RunNotFound", "RUN_COLUMNS", "BODY_COLUMNS", "KIND_NAMES"]
