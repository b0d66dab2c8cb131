"""Readers for one mps2d run's output (layout: output/output.hpp).

A run folder holds STEM.h5 (everything), STEM.xdmf (the snapshots for
ParaView) and STEM_series.csv (the time series as text); STEM is the scene's
output.stem. Every function here takes the run folder, the .h5 file or the
_series.csv file:

    import mps2d
    s = mps2d.load_series("out/tank")          # {"time": array, "barge_x": ...}
    snap = mps2d.load_snapshot("out/tank", -1)  # the last snapshot
    t = mps2d.snapshot_times("out/tank")
    run = mps2d.load_run("out/tank")           # series split by body, gauge, probe

Series columns: the run's own (time, dt, cg_iterations, ...), then
NAME_COLUMN for every body (barge_x, barge_theta, ...), gauge_NAME and
probe_NAME. Names may hold '_', so do not split a column at '_': use
load_run / split_series, which take the body, gauge and probe names from the
run's resolved options.

The files can be read while the run is still writing them (the writer does
not lock them); you then see the state of the writer's last flush.
"""
import argparse
import os
import re
import sys

# The writer opens the file without HDF5 file locking; a reader that locks
# cannot open it while the run is going. Must be set before h5py loads HDF5.
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")

import numpy as np  # noqa: E402

KIND_NAMES = {0: "fluid", 1: "wall", 2: "dummy", 3: "body"}
SNAPSHOT_FIELDS = ("position", "velocity", "pressure", "number_density", "kind",
                   "free_surface", "id", "group")
# The run's own columns (app/runner.cpp), the ones that belong to no body,
# gauge or probe.
RUN_COLUMNS = ("time", "dt", "cg_iterations", "cg_residual", "max_speed", "kinetic_energy",
               "potential_energy", "n_fluid", "n_wall", "n_dummy", "n_body", "n_free_surface",
               "collisions", "courant", "energy_gain")
# Every body writes these first (bodies/body_series.cpp); restraints add more.
BODY_COLUMNS = ("x", "y", "theta", "vx", "vy", "omega", "Fx", "Fy", "Mz")
CSV_SUFFIX = "_series.csv"


class RunNotFound(FileNotFoundError):
    """The path holds no mps2d run (no STEM.h5 or STEM_series.csv)."""


class RunFiles:
    """Where one run's files are: folder, stem, h5 and csv (None when absent)."""

    def __init__(self, folder, stem, h5, csv):
        self.folder, self.stem, self.h5, self.csv = folder, stem, h5, csv

    def __repr__(self):
        return f"RunFiles(folder={self.folder!r}, stem={self.stem!r}, h5={self.h5!r}, csv={self.csv!r})"


def _stems(folder):
    """Run stems in a folder: every STEM.h5 and STEM_series.csv."""
    stems = set()
    for n in os.listdir(folder):
        if not os.path.isfile(os.path.join(folder, n)):
            continue
        if n.endswith(".h5"):
            stems.add(n[:-3])
        elif n.endswith(CSV_SUFFIX):
            stems.add(n[:-len(CSV_SUFFIX)])
    return sorted(s for s in stems if s)


def find_run(path, stem=None):
    """The run at `path` (a run folder, its STEM.h5 or its STEM_series.csv).

    A folder with more than one run needs `stem`. Raises RunNotFound, with the
    reason, when there is no run there."""
    path = os.fspath(path)
    if os.path.isfile(path):
        folder, name = os.path.split(path)
        folder = folder or "."
        if name.endswith(".h5"):
            stem = name[:-3]
        elif name.endswith(CSV_SUFFIX):
            stem = name[:-len(CSV_SUFFIX)]
        else:
            raise RunNotFound(f"{path}: not an mps2d run file (expected STEM.h5 or STEM{CSV_SUFFIX})")
    elif os.path.isdir(path):
        folder = path
        if stem is None:
            stems = _stems(folder)
            if not stems:
                hint = ""
                if os.path.exists(os.path.join(folder, "summary.csv")) or os.path.exists(
                        os.path.join(folder, "sweep.csv")):
                    hint = (" (it holds a compare_bodies result: plot it with scripts/plot_comparison.py,"
                            " or plot one of its runs, e.g. " + os.path.join(folder, "passive_solid") + ")")
                raise RunNotFound(f"{path}: no mps2d run here (no STEM.h5 or STEM{CSV_SUFFIX}){hint}")
            if len(stems) > 1:
                raise RunNotFound(f"{path}: holds more than one run ({', '.join(stems)}): name one with stem=")
            stem = stems[0]
    else:
        raise RunNotFound(f"{path}: no such file or folder")
    h5 = os.path.join(folder, stem + ".h5")
    csv = os.path.join(folder, stem + CSV_SUFFIX)
    files = RunFiles(folder, stem, h5 if os.path.isfile(h5) else None, csv if os.path.isfile(csv) else None)
    if files.h5 is None and files.csv is None:
        raise RunNotFound(f"{path}: no run with stem '{stem}' (neither {stem}.h5 nor {stem}{CSV_SUFFIX})")
    return files


def _h5py():
    try:
        import h5py
    except ImportError as e:
        raise ImportError("reading STEM.h5 needs h5py (Debian: apt-get install python3-h5py; "
                          "a venv needs --system-site-packages to see it)") from e
    return h5py


def _h5(path, stem=None):
    h5py = _h5py()
    files = find_run(path, stem)
    if files.h5 is None:
        raise RunNotFound(f"{files.folder}: the run '{files.stem}' has no {files.stem}.h5 (only its CSV)")
    return h5py.File(files.h5, "r")


def _str(v):
    """An HDF5 string attribute as str (h5py gives str, bytes or numpy scalars)."""
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray) and v.shape == ():
        return _str(v[()])
    return str(v)


def _column_name(c):
    # Files written before the separator became '_' had barge.x, gauge.g4:
    # read them under today's names (no section name holds a '.').
    return c.replace(".", "_")


def read_attributes(path, stem=None):
    """Root attributes of STEM.h5 (scene, options, version, command_line,
    status, ...) as str."""
    with _h5(path, stem) as f:
        return {k: _str(v) for k, v in f.attrs.items()}


def _h5_columns(f):
    if "series" not in f:
        return []
    g = f["series"]
    if "columns" in g.attrs:
        return [_str(c) for c in g.attrs["columns"] if _str(c) in g]
    return sorted(g.keys())


def series_columns(path, stem=None):
    """Series column names in the writer's order."""
    return list(load_series(path, stem).keys())


def _csv_series(csv):
    with open(csv, newline="") as fh:
        text = fh.read()
    lines = text.split("\n")
    header = [c.strip() for c in lines[0].split(",")] if lines and lines[0] else []
    if not header:
        raise ValueError(f"{csv}: empty, no header line")
    # A run still going may have flushed a partial last line: keep only
    # complete rows (newline-terminated, one field per column).
    body = lines[1:-1] if not text.endswith("\n") or len(lines) < 2 else lines[1:]
    rows = [ln for ln in body if ln and ln.count(",") == len(header) - 1]
    data = np.loadtxt(rows, delimiter=",", ndmin=2, dtype=float) if rows else np.zeros((0, len(header)))
    return {_column_name(c): data[:, i].copy() for i, c in enumerate(header)}


def load_series(path, stem=None, source="auto"):
    """{column name: 1-D float64 array}, in the writer's column order.

    source: "h5" (STEM.h5), "csv" (STEM_series.csv) or "auto" (the h5 when
    there is one, else the CSV)."""
    files = find_run(path, stem)
    if source not in ("auto", "h5", "csv"):
        raise ValueError(f"source must be 'auto', 'h5' or 'csv', not {source!r}")
    # A _series.csv named explicitly is read as such.
    named_csv = os.fspath(path).endswith(CSV_SUFFIX) and os.path.isfile(path)
    use_h5 = source == "h5" or (source == "auto" and files.h5 is not None and not named_csv)
    if use_h5:
        with _h5(files.h5) as f:
            return {_column_name(c): f["series"][c][()] for c in _h5_columns(f)}
    if files.csv is None:
        raise RunNotFound(f"{files.folder}: the run '{files.stem}' has no {files.stem}{CSV_SUFFIX}")
    return _csv_series(files.csv)


def _snapshot_names(f):
    if "snapshots" not in f:
        return []
    return sorted(f["snapshots"].keys(), key=lambda s: (len(s), s))


def snapshot_count(path, stem=None):
    with _h5(path, stem) as f:
        return len(_snapshot_names(f))


def snapshot_times(path, stem=None):
    """1-D array of the snapshot times [s], in write order."""
    with _h5(path, stem) as f:
        names = _snapshot_names(f)
        return np.array([float(f["snapshots"][n].attrs["time"]) for n in names], dtype=float)


def load_snapshot(path, k=-1, stem=None):
    """Snapshot k (0-based write order; negative counts from the end) as a dict:
    name, time [s], step, failure (present only on a failed run's last state),
    and the arrays position (N x 2) [m], velocity (N x 2) [m/s], pressure [Pa],
    number_density, kind (0 fluid, 1 wall, 2 dummy, 3 body), free_surface, id,
    group."""
    with _h5(path, stem) as f:
        names = _snapshot_names(f)
        if not names:
            raise IndexError("no snapshots")
        if not -len(names) <= k < len(names):
            raise IndexError(f"snapshot {k} out of range (there are {len(names)})")
        name = names[k]
        g = f["snapshots"][name]
        d = {"name": name, "time": float(g.attrs["time"]), "step": int(g.attrs["step"])}
        if "failure" in g.attrs:
            d["failure"] = _str(g.attrs["failure"])
        for field in SNAPSHOT_FIELDS:
            if field in g:
                d[field] = g[field][()]
        return d


def nearest_snapshot(path, t, stem=None):
    """The snapshot whose time is nearest to t [s]."""
    times = snapshot_times(path, stem)
    if not len(times):
        raise IndexError("no snapshots")
    return load_snapshot(path, int(np.argmin(np.abs(times - t))), stem)


_SECTION = re.compile(r"^(body|gauge|probe)\.([^.\s]+)\.\S+\s*=", re.M)


def section_names(path, stem=None):
    """{"body": [...], "gauge": [...], "probe": [...]}: the run's bodies, wave
    gauges and pressure probes in scene order, from STEM.h5's resolved options.
    With only the CSV, from the columns: a body is a NAME with the columns
    NAME_x, NAME_y, NAME_theta and NAME_omega; gauge_* and probe_* columns left
    over are gauges and probes."""
    files = find_run(path, stem)
    if files.h5 is not None:
        opts = read_attributes(files.h5).get("options", "")
        out = {"body": [], "gauge": [], "probe": []}
        for kind, name in _SECTION.findall(opts):
            if name not in out[kind]:
                out[kind].append(name)
        return out
    return _names_from_columns(list(load_series(files.csv).keys()))


def _names_from_columns(cols):
    have = set(cols)
    bodies = [c[:-len("_theta")] for c in cols if c.endswith("_theta")
              and all(c[:-len("theta")] + k in have for k in ("x", "y", "omega"))]
    owned = set()
    for b in bodies:
        owned.update(c for c in cols if c.startswith(b + "_"))
    gauges = [c[len("gauge_"):] for c in cols if c.startswith("gauge_") and c not in owned]
    probes = [c[len("probe_"):] for c in cols if c.startswith("probe_") and c not in owned]
    return {"body": bodies, "gauge": gauges, "probe": probes}


def split_series(series, bodies=(), gauges=(), probes=()):
    """Splits a load_series dict by owner:
    {"run": {column: array}, "bodies": {NAME: {column: array}},
     "gauges": {NAME: array}, "probes": {NAME: array}, "other": {...}}.
    A body's columns are NAME_COLUMN with the body's own column names as keys
    (x, y, theta, ..., hinge_Fx, mooring1_T). When one body's name starts
    another's (a and a_b), a column goes to the longest name it starts with:
    the run refuses two sections that make the same column, so that is exact."""
    out = {"run": {}, "bodies": {b: {} for b in bodies}, "gauges": {}, "probes": {}, "other": {}}
    gauge_cols = {"gauge_" + g: g for g in gauges}
    probe_cols = {"probe_" + p: p for p in probes}
    by_length = sorted(bodies, key=len, reverse=True)
    for c, v in series.items():
        if c in gauge_cols:
            out["gauges"][gauge_cols[c]] = v
            continue
        if c in probe_cols:
            out["probes"][probe_cols[c]] = v
            continue
        owner = next((b for b in by_length if c.startswith(b + "_")), None)
        if owner is not None:
            out["bodies"][owner][c[len(owner) + 1:]] = v
        elif c in RUN_COLUMNS:
            out["run"][c] = v
        else:
            out["other"][c] = v
    return out


def load_run(path, stem=None, source="auto"):
    """The whole run's series, split by owner (split_series), with
    "files" (RunFiles), "series" (the flat dict), "attributes" (root
    attributes of the h5, {} with only the CSV) and "snapshot_times"."""
    files = find_run(path, stem)
    series = load_series(files.h5 or files.csv, source=source)
    if source == "csv":
        names = _names_from_columns(list(series.keys()))
    else:
        names = section_names(files.h5 or files.csv)
    run = split_series(series, names["body"], names["gauge"], names["probe"])
    run["files"] = files
    run["series"] = series
    run["attributes"] = read_attributes(files.h5) if files.h5 else {}
    run["snapshot_times"] = snapshot_times(files.h5) if files.h5 else np.zeros(0)
    return run


# ---------------------------------------------------------------- command line

def _fmt(v):
    return f"{v:.10g}"


def print_run(path, out=sys.stdout, stem=None):
    files = find_run(path, stem)
    p = lambda *a: print(*a, file=out)  # noqa: E731
    p(f"run:           {files.stem} in {files.folder}")
    if files.h5:
        attrs = read_attributes(files.h5)
        for key in ("version", "status", "command_line"):
            p(f"{key + ':':15}{attrs.get(key, '<missing>')}")
        extra = [k for k in attrs if k not in ("version", "status", "command_line", "scene", "options")]
        for key in extra:
            p(f"{key + ':':15}{attrs[key]}")
        n_scene = len(attrs.get("scene", "").splitlines())
        n_opts = len(attrs.get("options", "").splitlines())
        p(f"scene:         {n_scene} lines, options: {n_opts} lines (--attribute scene|options to print)")
    else:
        p(f"(no {files.stem}.h5: series from {files.csv})")
    names = section_names(files.h5 or files.csv)
    for kind, label in (("body", "bodies:"), ("gauge", "gauges:"), ("probe", "probes:")):
        if names[kind]:
            p(f"{label:15}{', '.join(names[kind])}")
    series = load_series(files.h5 or files.csv)
    p(f"series:        {len(series)} columns")
    for name, v in series.items():
        last = _fmt(v[-1]) if len(v) else "-"
        p(f"  {name:24} length {len(v):8d}  last {last}")
    if files.h5:
        t = snapshot_times(files.h5)
        if len(t):
            p(f"snapshots:     {len(t)}, time {_fmt(t[0])} .. {_fmt(t[-1])}")
        else:
            p("snapshots:     0")


def print_snapshot(path, k, out=sys.stdout, stem=None):
    s = load_snapshot(path, k, stem)
    p = lambda *a: print(*a, file=out)  # noqa: E731
    n = len(s.get("id", []))
    p(f"snapshot {s['name']}: time {_fmt(s['time'])}, step {s['step']}, {n} particles")
    if "failure" in s:
        p(f"  failure: {s['failure']}")
    kind = s.get("kind", np.zeros(0, dtype=np.int8))
    for code, name in KIND_NAMES.items():
        p(f"  {name:6} {int(np.count_nonzero(kind == code)):8d}")
    other = int(np.count_nonzero(~np.isin(kind, list(KIND_NAMES))))
    if other:
        p(f"  other  {other:8d}")
    if "free_surface" in s:
        p(f"  free surface {int(np.count_nonzero(s['free_surface'])):8d}")
    pr = s.get("pressure")
    if pr is not None and len(pr):
        p(f"  pressure min {_fmt(np.min(pr))}  max {_fmt(np.max(pr))}")
        fluid = pr[kind == 0] if len(kind) == len(pr) else pr[:0]
        if len(fluid):
            p(f"  fluid pressure min {_fmt(np.min(fluid))}  max {_fmt(np.max(fluid))}")
    if "position" in s and n:
        x = s["position"]
        p(f"  x range {_fmt(x[:, 0].min())} .. {_fmt(x[:, 0].max())}, "
          f"y range {_fmt(x[:, 1].min())} .. {_fmt(x[:, 1].max())}")
    if "velocity" in s and n:
        p(f"  max speed {_fmt(np.max(np.hypot(s['velocity'][:, 0], s['velocity'][:, 1])))}")


def main(argv=None, prog=None):
    ap = argparse.ArgumentParser(prog=prog, description="Summarise an mps2d run (its folder, STEM.h5 or "
                                 "STEM_series.csv). Exit 0, or 1 when the path holds no readable run.")
    ap.add_argument("path", help="the run folder, its .h5 file or its _series.csv file")
    ap.add_argument("--stem", help="which run, when the folder holds more than one")
    ap.add_argument("--snapshot", type=int, metavar="K", help="summarise snapshot K (0-based; -1 = last)")
    ap.add_argument("--attribute", metavar="NAME", help="print root attribute NAME in full")
    a = ap.parse_args(argv)
    name = ap.prog
    try:
        if a.attribute:
            attrs = read_attributes(a.path, a.stem)
            if a.attribute not in attrs:
                print(f"{name}: {a.path}: no attribute '{a.attribute}' (have: {', '.join(attrs)})",
                      file=sys.stderr)
                return 1
            sys.stdout.write(attrs[a.attribute])
            if not attrs[a.attribute].endswith("\n"):
                sys.stdout.write("\n")
        elif a.snapshot is not None:
            print_snapshot(a.path, a.snapshot, stem=a.stem)
        else:
            print_run(a.path, stem=a.stem)
    except BrokenPipeError:  # e.g. piped into head
        sys.stderr.close()
        return 0
    except RunNotFound as e:
        print(f"{name}: {e}", file=sys.stderr)
        return 1
    except (OSError, KeyError, IndexError, ValueError) as e:
        print(f"{name}: {a.path}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(prog="python3 -m mps2d.io"))
