"""Figures of any mps2d run folder.

    python3 -m mps2d.plot RUNDIR [--out DIR] [--stem STEM]     (or: mps2d-plot RUNDIR)
    mps2d.plot_run("out/tank")                                # from Python

Writes, into DIR (default RUNDIR), one PNG per series group of the run, each
named after the run's STEM:

    STEM_body_NAME.png   per body: x, y [m], roll theta [deg]; vx, vy [m/s],
                         omega [deg/s]; hydrodynamic force Fx, Fy [N/m] and
                         moment Mz [N m/m] with the restraint (Rx, Ry, Rz) and
                         hinge reaction (hinge_Fx, hinge_Fy) when the body has
                         them; line tensions (*_T) [N/m] below
    STEM_gauges.png      every wave gauge's elevation [m] against time
    STEM_probes.png      every pressure probe's pressure [Pa] against time
    STEM_energy.png      fluid kinetic and potential energy [J/m] (potential
                         as the change from the first step) and the step's
                         energy gain over its allowance
    STEM_solver.png      time step, CG iterations and residual, Courant
                         number and fastest speed, particle counts
    STEM_snapshot.png    the last snapshot: particles coloured by pressure
                         (bodies black, dummies left out)
    STEM_other.png       columns of no known group, if any

Exit status 0 when the figures were written, 2 when the path holds no run
(the message says why) or the run has no series rows yet.
"""
import argparse
import os
import sys

import numpy as np

from . import io


def _figure(rows, cols, width=10.0, row_height=2.2):
    # The object-oriented API without pyplot: no backend is selected and no
    # global figure state is touched, so plot_run is safe inside a notebook
    # or a program that uses another backend.
    from matplotlib.figure import Figure
    fig = Figure(figsize=(width, max(2.6, row_height * rows + 0.8)))
    axes = fig.subplots(rows, cols, squeeze=False, sharex=True)
    return fig, axes


def _finish(fig, axes, title, path):
    for ax in axes.flat:
        if ax.has_data():
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7, loc="best")
        else:
            ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def _body_figure(name, cols, t, title, path):
    deg = np.degrees
    panels = [
        [("x [m]", [("x", 1.0)]), ("vx [m/s]", [("vx", 1.0)]),
         ("force x [N/m]", [("Fx", 1.0), ("Rx", 1.0), ("hinge_Fx", 1.0)])],
        [("y [m]", [("y", 1.0)]), ("vy [m/s]", [("vy", 1.0)]),
         ("force y [N/m]", [("Fy", 1.0), ("Ry", 1.0), ("hinge_Fy", 1.0)])],
        [("roll theta [deg]", [("theta", deg)]), ("omega [deg/s]", [("omega", deg)]),
         ("moment [N m/m]", [("Mz", 1.0), ("Rz", 1.0)])],
    ]
    used = {k for row in panels for _, items in row for k, _ in items}
    tensions = [k for k in cols if k.endswith("_T") and k not in used]
    extra = [k for k in cols if k not in used and k not in tensions]
    rows = 3 + bool(tensions) + bool(extra)
    fig, axes = _figure(rows, 3, width=12.0)
    for r, row in enumerate(panels):
        for c, (label, items) in enumerate(row):
            ax = axes[r][c]
            for k, scale in items:
                if k in cols:
                    v = scale(cols[k]) if callable(scale) else cols[k] * scale
                    ax.plot(t, v, lw=1.0, label=(f"{name}_{k}" if len(items) > 1 else None))
            ax.set_ylabel(label, fontsize=8)
    r = 3
    for group, label in ((tensions, "line tension [N/m]"), (extra, "other")):
        if not group:
            continue
        gs = axes[r][0].get_gridspec()
        for ax in axes[r]:
            ax.remove()
        ax = fig.add_subplot(gs[r, :], sharex=axes[0][0])
        for k in group:
            ax.plot(t, cols[k], lw=1.0, label=f"{name}_{k}")
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
        ax.set_xlabel("time [s]")
        r += 1
    for ax in axes[2]:
        ax.tick_params(labelbottom=True)
    return _finish(fig, axes[:3], title, path)


def _stacked(t, named, ylabel, title, path, prefix):
    n = len(named)
    overlay = n > 8  # more panels than one page holds: one axis, a legend
    fig, axes = _figure(1 if overlay else n, 1, row_height=1.6)
    for i, (k, v) in enumerate(named.items()):
        ax = axes[0][0] if overlay else axes[i][0]
        ax.plot(t, v, lw=1.0, label=(prefix + k) if overlay else None)
        ax.set_ylabel(ylabel if overlay else f"{k}\n{ylabel}", fontsize=8)
    return _finish(fig, axes, title, path)


def _energy(run_cols, t, title, path):
    fig, axes = _figure(2, 1)
    ax = axes[0][0]
    if "kinetic_energy" in run_cols:
        ax.plot(t, run_cols["kinetic_energy"], lw=1.0, label="kinetic")
    if "potential_energy" in run_cols:
        pe = run_cols["potential_energy"]
        ax.plot(t, pe - pe[0], lw=1.0, label="potential - potential(t0)")
    ax.set_ylabel("fluid energy [J/m]", fontsize=8)
    if "energy_gain" in run_cols:
        axes[1][0].plot(t, run_cols["energy_gain"], lw=1.0)
        axes[1][0].set_ylabel("energy gain over\nits allowance [J/m]", fontsize=8)
    return _finish(fig, axes, title, path)


def _solver(run_cols, t, title, path):
    fig, axes = _figure(3, 2, width=12.0)
    spec = [
        (0, 0, "dt [s]", ["dt"], False),
        (0, 1, "CG iterations", ["cg_iterations"], False),
        (1, 0, "CG residual", ["cg_residual"], True),
        (1, 1, "Courant number", ["courant"], False),
        (2, 0, "fastest speed [m/s]", ["max_speed"], False),
        (2, 1, "particles", ["n_fluid", "n_wall", "n_dummy", "n_body", "n_free_surface", "collisions"], False),
    ]
    for r, c, label, keys, log in spec:
        ax = axes[r][c]
        for k in keys:
            if k in run_cols:
                ax.plot(t, run_cols[k], lw=1.0, label=(k if len(keys) > 1 else None))
        if log and ax.has_data() and np.nanmax(run_cols[keys[0]]) > 0:
            ax.set_yscale("log")
        ax.set_ylabel(label, fontsize=8)
    return _finish(fig, axes, title, path)


def _snapshot(files, title, path):
    from matplotlib.figure import Figure
    s = io.load_snapshot(files.h5, -1)
    if "position" not in s or not len(s["position"]):
        return None
    x, kind = s["position"], s.get("kind", np.zeros(len(s["position"]), dtype=np.int8))
    p = s.get("pressure", np.zeros(len(x)))
    span = np.ptp(x, axis=0)
    aspect = span[1] / span[0] if span[0] > 0 else 1.0
    fig = Figure(figsize=(10.0, min(8.0, max(2.5, 10.0 * aspect)) + 0.8))
    ax = fig.subplots()
    shown = (kind == 0) | (kind == 1)
    if np.any(shown):
        sc = ax.scatter(x[shown, 0], x[shown, 1], c=p[shown], s=1.0, cmap="viridis", linewidths=0)
        fig.colorbar(sc, ax=ax, label="pressure [Pa]", shrink=0.9)
    body = kind == 3
    if np.any(body):
        ax.scatter(x[body, 0], x[body, 1], s=1.0, c="k", linewidths=0)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    when = f"t = {s['time']:.4g} s (step {s['step']})"
    if "failure" in s:
        when += ", failed: " + s["failure"]
    ax.set_title(f"{title}: {when}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def plot_run(rundir, outdir=None, stem=None):
    """Writes the run's figures (see the module's doc) into outdir (default:
    the run's folder) and returns their paths. Raises mps2d.RunNotFound when
    rundir holds no run and ValueError when the run has no series rows."""
    files = io.find_run(rundir, stem)
    run = io.load_run(files.h5 or files.csv)
    t = run["series"].get("time")
    if t is None or not len(t):
        raise ValueError(f"{files.folder}: the run '{files.stem}' has no series rows yet")
    outdir = files.folder if outdir is None else os.fspath(outdir)
    os.makedirs(outdir, exist_ok=True)
    out = lambda what: os.path.join(outdir, f"{files.stem}_{what}.png")  # noqa: E731
    status = run["attributes"].get("status", "")
    title = files.stem + ("" if status in ("", "completed") else f" ({status})")
    written = []
    for name, cols in run["bodies"].items():
        if cols:
            written.append(_body_figure(name, cols, t, f"{title}: body {name}", out("body_" + name)))
    if run["gauges"]:
        written.append(_stacked(t, run["gauges"], "elevation [m]", f"{title}: wave gauges", out("gauges"),
                                "gauge_"))
    if run["probes"]:
        written.append(_stacked(t, run["probes"], "pressure [Pa]", f"{title}: pressure probes", out("probes"),
                                "probe_"))
    rc = run["run"]
    if any(k in rc for k in ("kinetic_energy", "potential_energy", "energy_gain")):
        written.append(_energy(rc, t, f"{title}: energy", out("energy")))
    if any(k in rc for k in ("dt", "cg_iterations", "courant", "max_speed")):
        written.append(_solver(rc, t, f"{title}: solver", out("solver")))
    if run["other"]:
        written.append(_stacked(t, run["other"], "", f"{title}: other columns", out("other"), ""))
    if files.h5 and len(run["snapshot_times"]):
        snap = _snapshot(files, title, out("snapshot"))
        if snap:
            written.append(snap)
    return written


def main(argv=None, prog=None):
    ap = argparse.ArgumentParser(prog=prog, description="Plot an mps2d run: one PNG per series group "
                                 "(bodies, gauges, probes, energy, solver) and the last snapshot.")
    ap.add_argument("rundir", help="the run folder (or its STEM.h5 / STEM_series.csv)")
    ap.add_argument("--out", metavar="DIR", help="where the PNGs go (default: the run folder)")
    ap.add_argument("--stem", help="which run, when the folder holds more than one")
    a = ap.parse_args(argv)
    try:
        paths = plot_run(a.rundir, a.out, a.stem)
    except (io.RunNotFound, ValueError) as e:
        print(f"{ap.prog}: {e}", file=sys.stderr)
        return 2
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(prog="python3 -m mps2d.plot"))
