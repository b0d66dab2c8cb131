"""Renders a run's snapshots to PNG frames with ParaView.

    pvpython scripts/render_frames.py RUNDIR/STEM.xdmf OUTDIR [options]

Debian's ParaView renders through X; without a display (DISPLAY unset) the
script starts its own virtual one with Xvfb (Debian's `xvfb`) for the run.

Writes OUTDIR/STEM_NNNNNN.png, one per snapshot (NNNNNN = the snapshot index,
as /snapshots/NNNNNN in STEM.h5): fluid particles as point Gaussians coloured
by pressure (one colour scale for all frames, with a colour bar), wall and
dummy particles grey (dummies darker), body particles coloured by their group
(one colour per body), and the time in the corner. The camera is fixed for
the whole run: the first snapshot's extent with a margin, the colour bar on
the right. Make a film of the frames with e.g.
    ffmpeg -framerate 10 -i OUTDIR/STEM_%06d.png film.mp4

Gauges (vertical lines), probes (crosses), the absorber (a shaded band from
where its damping starts to where it peaks) and the wavemaker's face at rest
are marked from the run's `instruments` attribute (needs h5py); x and y axes
in metres frame every picture.

Options (--help lists them too):
    --size W H             frame size in pixels (default 1280 720)
    --every K              every K-th snapshot only (default 1: all)
    --snapshot K           only snapshot K (repeatable; -1 is the last)
    --time T               only the snapshot nearest to t = T s (repeatable)
    --pressure-range A B   colour scale [Pa] (default: 0 to the largest fluid
                           pressure of all rendered snapshots, read first)
    --radius R             particle radius [m] (default: half the particle
                           spacing, measured in the first snapshot)
    --no-marks             no gauges, probes, absorber or paddle marks
    --no-axes              no axes

Exit status 0 when every frame is written, 2 on bad input (a missing file,
bad options, no display and no Xvfb for an X-only ParaView), with a message.
"""
import argparse
import atexit
import os
import select
import shutil
import subprocess
import sys

KIND_FLUID, KIND_WALL, KIND_DUMMY, KIND_BODY = 0, 1, 2, 3
BODY_COLOURS = [(0.89, 0.10, 0.11), (1.00, 0.50, 0.00), (0.60, 0.31, 0.64), (0.30, 0.69, 0.29),
                (0.65, 0.34, 0.16), (0.97, 0.51, 0.75), (1.00, 1.00, 0.20), (0.60, 0.60, 0.60)]


def fail(msg):
    print("render_frames.py: " + msg, file=sys.stderr)
    sys.exit(2)


def parse_args(argv):
    p = argparse.ArgumentParser(prog="render_frames.py", description="Renders an mps2d run's snapshots to PNG frames.")
    p.add_argument("xdmf", help="RUNDIR/STEM.xdmf")
    p.add_argument("outdir", help="folder for the PNG frames (created)")
    p.add_argument("--size", nargs=2, type=int, default=[1280, 720], metavar=("W", "H"),
                   help="frame size in pixels (default 1280 720)")
    p.add_argument("--every", type=int, default=1, metavar="K", help="every K-th snapshot only (default 1: all)")
    p.add_argument("--snapshot", type=int, action="append", metavar="K",
                   help="only snapshot K (repeatable; negative counts from the end: -1 is the last)")
    p.add_argument("--time", type=float, action="append", metavar="T",
                   help="only the snapshot nearest to t = T s (repeatable)")
    p.add_argument("--pressure-range", nargs=2, type=float, metavar=("A", "B"),
                   help="colour scale [Pa] (default: 0 to the largest fluid pressure of the rendered snapshots)")
    p.add_argument("--radius", type=float, metavar="R",
                   help="particle radius [m] (default: half the particle spacing of the first snapshot)")
    p.add_argument("--no-marks", action="store_true", help="do not mark gauges, probes, the absorber or the paddle")
    p.add_argument("--no-axes", action="store_true", help="no x and y axes")
    a = p.parse_args(argv)
    if a.size[0] < 16 or a.size[1] < 16:
        fail("--size %d %d: both must be at least 16 pixels" % tuple(a.size))
    if a.every < 1:
        fail("--every %d: must be at least 1" % a.every)
    if a.every != 1 and (a.snapshot or a.time):
        fail("--every %d: give it or --snapshot/--time, not both" % a.every)
    if a.pressure_range and not a.pressure_range[0] < a.pressure_range[1]:
        fail("--pressure-range %g %g: the first must be below the second" % tuple(a.pressure_range))
    if a.radius is not None and not a.radius > 0:
        fail("--radius %g: must be positive" % a.radius)
    if not os.path.isfile(a.xdmf):
        fail("no such file: '%s'" % a.xdmf)
    if not os.path.isfile(os.path.splitext(a.xdmf)[0] + ".h5"):
        fail("'%s' has no HDF5 file '%s' beside it" % (a.xdmf, os.path.splitext(a.xdmf)[0] + ".h5"))
    return a


def _die_with_parent():
    """In the Xvfb child: SIGTERM when this process ends, even by a crash."""
    import ctypes
    import signal
    PR_SET_PDEATHSIG = 1
    ctypes.CDLL(None).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


def ensure_display(size):
    """Debian's ParaView renders through X only (and crashes without a
    display): with no DISPLAY, start a private Xvfb for this process."""
    from vtkmodules.vtkRenderingCore import vtkRenderWindow
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the window factory)
    if os.environ.get("DISPLAY") or "XOpenGL" not in vtkRenderWindow().GetClassName():
        return
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        fail("this ParaView renders through X, there is no display (DISPLAY is not set) and no Xvfb "
             "to make one (Debian: apt-get install xvfb xauth)")
    # -displayfd: Xvfb picks a free display number itself and writes it to
    # the pipe once it accepts connections (no race between parallel runs).
    # -noreset: ParaView's OpenGL probe opens and closes a connection; a
    # server that then resets can refuse the next one (xvfb-run -a failed so
    # in 1 run of 3 on a loaded machine, "bad X server connection"; with
    # -noreset, 0 of 6).
    r, w = os.pipe()
    screen = "%dx%dx24" % (max(1920, size[0]), max(1080, size[1]))
    proc = subprocess.Popen([xvfb, "-displayfd", str(w), "-screen", "0", screen, "-nolisten", "tcp", "-noreset"],
                            pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            preexec_fn=_die_with_parent)
    os.close(w)
    atexit.register(lambda: (proc.terminate(), proc.wait(10)))
    number = b""
    while not number.endswith(b"\n"):
        ready, _, _ = select.select([r], [], [], 30.0)
        chunk = os.read(r, 16) if ready else b""
        if not chunk:
            fail("Xvfb gave no display number (exit status %s)" % proc.poll())
        number += chunk
    os.close(r)
    os.environ["DISPLAY"] = ":" + number.decode().strip()


def particle_spacing(data):
    """Median distance from a particle to its nearest neighbour (~ l0)."""
    from vtkmodules.vtkCommonCore import vtkIdList
    from vtkmodules.vtkCommonDataModel import vtkPointLocator
    n = data.GetNumberOfPoints()
    if n < 2:
        return 0.0
    loc = vtkPointLocator()
    loc.SetDataSet(data)
    loc.BuildLocator()
    ids = vtkIdList()
    d = []
    for i in range(0, n, max(1, n // 500)):
        x = data.GetPoint(i)
        loc.FindClosestNPoints(2, x, ids)
        y = data.GetPoint(ids.GetId(1) if ids.GetId(0) == i else ids.GetId(0))
        d.append(((x[0] - y[0]) ** 2 + (x[1] - y[1]) ** 2) ** 0.5)
    d.sort()
    return d[len(d) // 2]


def pick_frames(a, times):
    """Snapshot indices to render: --snapshot and --time picks, else every K-th."""
    if not (a.snapshot or a.time):
        return list(range(0, len(times), a.every))
    picked = set()
    for k in a.snapshot or []:
        if not -len(times) <= k < len(times):
            fail("--snapshot %d: the run has snapshots 0 to %d" % (k, len(times) - 1))
        picked.add(k % len(times))
    for t in a.time or []:
        picked.add(min(range(len(times)), key=lambda k: abs(times[k] - t)))
    return sorted(picked)


def read_instruments(xdmf):
    """The run's `instruments` table: [(kind, name, [numbers])]; [] when the
    run has none or h5py is not importable (said on stderr)."""
    try:
        import h5py
    except ImportError:
        print("render_frames.py: no h5py here, so no gauges, probes or absorber are marked", file=sys.stderr)
        return []
    with h5py.File(os.path.splitext(xdmf)[0] + ".h5", "r") as f:
        table = f.attrs.get("instruments", "")
    if isinstance(table, bytes):
        table = table.decode()
    rows = []
    for line in str(table).splitlines():
        parts = line.split()
        if len(parts) >= 3:
            rows.append((parts[0], parts[1], [float(v) for v in parts[2:]]))
    return rows


def show_marks(simple, view, rows, bounds, radius):
    """Gauges as vertical lines over the picture's height, probes as crosses,
    the absorber as a translucent band, the paddle's face at rest as a line."""
    y0, y1 = bounds[2], bounds[3]
    colours = {"gauge": [0.0, 0.35, 0.9], "probe": [0.85, 0.0, 0.0], "wavemaker": [0.1, 0.1, 0.1]}

    def line(p1, p2, colour, width=2.0):
        d = simple.Show(simple.Line(Point1=p1 + [0.1], Point2=p2 + [0.1]), view)
        d.ColorArrayName = ["POINTS", ""]
        d.AmbientColor = d.DiffuseColor = colour
        d.LineWidth = width

    for kind, _name, v in rows:
        if kind in ("gauge", "wavemaker"):
            line([v[0], y0], [v[0], y1], colours[kind])
        elif kind == "probe":
            r = 3.0 * radius
            line([v[0] - r, v[1]], [v[0] + r, v[1]], colours[kind])
            line([v[0], v[1] - r], [v[0], v[1] + r], colours[kind])
        elif kind == "absorber":
            lo, hi = min(v[0], v[1]), max(v[0], v[1])
            band = simple.Plane(Origin=[lo, y0, -0.1], Point1=[hi, y0, -0.1], Point2=[lo, y1, -0.1])
            d = simple.Show(band, view)
            d.ColorArrayName = ["POINTS", ""]
            d.AmbientColor = d.DiffuseColor = [1.0, 0.85, 0.4]
            d.Opacity = 0.35
    names = {}
    for kind, name, _v in rows:
        names.setdefault(kind, []).append(name)
    legend = "   ".join("%s%s: %s" % (kind, "s" if len(n) > 1 else "", " ".join(n))
                        for kind, n in names.items())
    if legend:
        text = simple.Text(Text=legend + "\n(gauges blue, probes red, absorber shaded, paddle face black)")
        td = simple.Show(text, view)
        td.WindowLocation = "Lower Left Corner"
        td.Color = [0.0, 0.0, 0.0]
        td.FontSize = 13


def main(argv):
    a = parse_args(argv)
    ensure_display(a.size)
    from paraview import servermanager
    from paraview import simple

    stem = os.path.splitext(os.path.basename(a.xdmf))[0]
    reader = simple.Xdmf3ReaderS(FileName=[os.path.abspath(a.xdmf)])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues)
    if not times:
        fail("'%s' has no snapshots" % a.xdmf)
    frames = pick_frames(a, times)

    def select(kinds):
        return simple.Threshold(Input=reader, Scalars=["POINTS", "kind"], LowerThreshold=min(kinds),
                                UpperThreshold=max(kinds), ThresholdMethod="Between")

    fluid, wall, dummy, body = (select([k]) for k in (KIND_FLUID, KIND_WALL, KIND_DUMMY, KIND_BODY))

    reader.UpdatePipeline(times[0])
    first = servermanager.Fetch(reader)
    radius = a.radius if a.radius is not None else 0.5 * particle_spacing(first)
    if not radius > 0:
        fail("cannot measure the particle spacing in the first snapshot: give --radius")
    bounds = first.GetBounds()
    body.UpdatePipeline(times[0])
    groups = sorted({int(v) for v in body.PointData["group"].GetRange()}) if body.PointData["group"] else []
    if a.pressure_range:
        p_range = a.pressure_range
    else:
        p_max = 0.0
        for k in frames:
            fluid.UpdatePipeline(times[k])
            arr = fluid.PointData["pressure"]
            if arr is not None:
                p_max = max(p_max, arr.GetRange()[1])
        p_range = [0.0, p_max if p_max > 0 else 1.0]

    view = simple.CreateRenderView()
    view.ViewSize = a.size
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    try:  # ParaView >= 5.10 takes the background from the palette unless told
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass

    def gaussians(src, colour=None):
        d = simple.Show(src, view)
        d.SetRepresentationType("Point Gaussian")
        d.GaussianRadius = radius
        d.ShaderPreset = "Sphere"
        if colour is not None:
            simple.ColorBy(d, None)
            d.AmbientColor = d.DiffuseColor = colour
        return d

    gaussians(wall, (0.70, 0.70, 0.70))
    gaussians(dummy, (0.30, 0.30, 0.30))
    fd = gaussians(fluid)
    simple.ColorBy(fd, ("POINTS", "pressure"))
    lut = simple.GetColorTransferFunction("pressure")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.RescaleTransferFunction(p_range[0], p_range[1])
    lut.AutomaticRescaleRangeMode = "Never"
    bar = simple.GetScalarBar(lut, view)
    bar.Title = "pressure [Pa]"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.Visibility = 1
    fd.SetScalarBarVisibility(view, True)
    if groups:
        bd = gaussians(body)
        simple.ColorBy(bd, ("POINTS", "group"))
        glut = simple.GetColorTransferFunction("group")
        glut.InterpretValuesAsCategories = 1
        glut.Annotations = sum((["%d" % g, "body %d" % g] for g in range(groups[0], groups[-1] + 1)), [])
        glut.IndexedColors = sum((list(BODY_COLOURS[i % len(BODY_COLOURS)])
                                  for i in range(groups[-1] - groups[0] + 1)), [])
        bd.SetScalarBarVisibility(view, False)

    if not a.no_marks:
        show_marks(simple, view, read_instruments(a.xdmf), bounds, radius)
    if not a.no_axes:
        grid = view.AxesGrid
        grid.Visibility = 1
        grid.XTitle, grid.YTitle = "x [m]", "y [m]"
        grid.XTitleColor = grid.YTitleColor = grid.XLabelColor = grid.YLabelColor = [0.0, 0.0, 0.0]
        grid.GridColor = [0.6, 0.6, 0.6]
        grid.ShowGrid = 0

    label = simple.Text()
    ld = simple.Show(label, view)
    ld.WindowLocation = "Upper Left Corner"
    ld.Color = [0.0, 0.0, 0.0]
    ld.FontSize = 18

    # Fixed 2-D camera over the first snapshot's extent with a 5 % margin, and
    # a band on the right (a quarter of the width) for the colour bar.
    w, h = (bounds[1] - bounds[0]) * 1.1 + 2 * radius, (bounds[3] - bounds[2]) * 1.1 + 2 * radius
    cx, cy = 0.5 * (bounds[0] + bounds[1]) + 0.125 * w, 0.5 * (bounds[2] + bounds[3])
    w *= 1.25
    view.CameraPosition = [cx, cy, 10.0 * max(w, h, 1e-9)]
    view.CameraFocalPoint = [cx, cy, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.5 * max(h, w * a.size[1] / a.size[0])

    os.makedirs(a.outdir, exist_ok=True)
    for k in frames:
        view.ViewTime = times[k]
        label.Text = "%s   t = %.4f s" % (stem, times[k])
        out = os.path.join(a.outdir, "%s_%06d.png" % (stem, k))
        simple.SaveScreenshot(out, view, ImageResolution=a.size)
        if not os.path.isfile(out):
            print("render_frames.py: ParaView wrote no '%s'" % out, file=sys.stderr)
            sys.exit(1)
    print("%d frames in %s (%s_NNNNNN.png), pressure scale %g..%g Pa, particle radius %g m" %
          (len(frames), a.outdir, stem, p_range[0], p_range[1], radius))


if __name__ == "__main__":
    main(sys.argv[1:])
