"""Opens a run's STEM.xdmf with each of ParaView's XDMF readers and compares
what they read with STEM.h5 (read with h5py). Run by tests/test_paraview.sh:

    pvpython tests/paraview_check_xdmf.py RUNDIR/STEM.xdmf

For the legacy "XDMF Reader" (XDMFReader), Xdmf3ReaderS, Xdmf3ReaderT and
whatever OpenDataFile picks: the time steps equal the snapshots' `time`
attributes exactly (as doubles); at the first and the last step the points
are the `position` dataset, there is one 1-point vertex cell per particle
(covering every point once), and the point arrays are exactly the snapshot's
datasets, velocity as one vector of 2 components (3 with z = 0 are accepted:
the legacy reader pads it). Prints one line per reader; exit status 1 with
the failures listed, 0 if all pass.
"""
import os
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")  # as scripts/read_run.py

import h5py  # noqa: E402
import numpy as np  # noqa: E402
from paraview import servermanager  # noqa: E402
from paraview import simple  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

VERTEX_TYPES = {1, 2}  # VTK_VERTEX, VTK_POLY_VERTEX (what XDMF Polyvertex becomes)
SCALARS = ("pressure", "number_density", "kind", "free_surface", "id", "group")


def h5_snapshots(h5path):
    """[(time, {dataset: array})] in snapshot order, from the HDF5 file."""
    with h5py.File(h5path, "r") as f:
        g = f["snapshots"]
        return [(float(g[k].attrs["time"]), {d: g[k][d][()] for d in g[k]}) for k in sorted(g)]


def as_dataset(obj):
    """The one dataset of a reader's output (some readers wrap it in a multiblock)."""
    if obj.IsA("vtkMultiBlockDataSet"):
        it = obj.NewIterator()
        it.InitTraversal()
        found = []
        while not it.IsDoneWithTraversal():
            found.append(it.GetCurrentDataObject())
            it.GoToNextItem()
        if len(found) != 1:
            raise AssertionError("output is a multiblock of %d datasets, expected 1" % len(found))
        return found[0]
    return obj


def check_step(reader, t, want, errors, label):
    reader.UpdatePipeline(t)
    data = as_dataset(servermanager.Fetch(reader))
    n = len(want["id"])
    if data.GetNumberOfPoints() != n:
        errors.append("%s t=%r: %d points, the HDF5 snapshot has %d" % (label, t, data.GetNumberOfPoints(), n))
        return 0
    pts = vtk_to_numpy(data.GetPoints().GetData())
    if not (np.array_equal(pts[:, :2], want["position"]) and not np.any(pts[:, 2])):
        errors.append("%s t=%r: points differ from /position" % (label, t))
    if data.GetNumberOfCells() != n:
        errors.append("%s t=%r: %d cells, expected %d vertex cells" % (label, t, data.GetNumberOfCells(), n))
    else:
        types = {data.GetCellType(i) for i in range(n)}
        sizes = {data.GetCell(i).GetNumberOfPoints() for i in range(n)}
        if n > 0 and (not types <= VERTEX_TYPES or sizes != {1}):
            errors.append("%s t=%r: cell types %s with %s points, expected 1-point vertex cells" %
                          (label, t, sorted(types), sorted(sizes)))
        elif sorted(data.GetCell(i).GetPointId(0) for i in range(n)) != list(range(n)):
            errors.append("%s t=%r: the vertex cells do not cover every point once" % (label, t))
    pd = data.GetPointData()
    names = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
    if names != sorted(SCALARS + ("velocity",)):
        errors.append("%s t=%r: point arrays %s" % (label, t, names))
    for name in SCALARS:
        a = pd.GetArray(name)
        if a is None:
            continue
        if a.GetNumberOfComponents() != 1:
            errors.append("%s t=%r: %s has %d components" % (label, t, name, a.GetNumberOfComponents()))
        elif not np.array_equal(vtk_to_numpy(a).astype(np.float64), want[name].astype(np.float64)):
            errors.append("%s t=%r: %s differs from the HDF5 dataset" % (label, t, name))
    v = pd.GetArray("velocity")
    if v is not None:
        c = v.GetNumberOfComponents()
        vel = vtk_to_numpy(v).reshape(-1, c)
        if c not in (2, 3):
            errors.append("%s t=%r: velocity has %d components, expected a 2- or 3-component vector" % (label, t, c))
        elif not np.array_equal(vel[:, :2], want["velocity"]) or (c == 3 and np.any(vel[:, 2])):
            errors.append("%s t=%r: velocity differs from the HDF5 dataset" % (label, t))
    return v.GetNumberOfComponents() if v is not None else 0


def check_reader(label, reader, snaps, errors):
    reader.UpdatePipelineInformation()
    times = [float(t) for t in reader.TimestepValues]
    want_times = [t for t, _ in snaps]
    if times != want_times:
        errors.append("%s: time steps %s, the HDF5 snapshots' times are %s" %
                      (label, [repr(t) for t in times], [repr(t) for t in want_times]))
        return
    ncomp = 0
    for k in sorted({0, len(snaps) - 1}):
        ncomp = check_step(reader, snaps[k][0], snaps[k][1], errors, label)
    print("%-34s %d time steps (last t = %r), %d points, velocity with %s components" %
          (label, len(times), times[-1], len(snaps[-1][1]["id"]), ncomp))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: pvpython paraview_check_xdmf.py RUNDIR/STEM.xdmf")
    xdmf = sys.argv[1]
    snaps = h5_snapshots(os.path.splitext(xdmf)[0] + ".h5")
    if not snaps:
        sys.exit("FAIL: %s has no snapshots" % xdmf)
    errors = []
    readers = [("XDMF Reader (XDMFReader)", lambda: simple.XDMFReader(FileNames=[xdmf])),
               ("Xdmf3ReaderS", lambda: simple.Xdmf3ReaderS(FileName=[xdmf])),
               ("Xdmf3ReaderT", lambda: simple.Xdmf3ReaderT(FileName=[xdmf]))]
    for label, make in readers:
        check_reader(label, make(), snaps, errors)
    picked = simple.OpenDataFile(xdmf)
    check_reader("OpenDataFile -> " + picked.GetXMLName(), picked, snaps, errors)
    if errors:
        print("FAIL:\n  " + "\n  ".join(errors))
        sys.exit(1)
    print("OK: %s reads the same with every reader" % xdmf)


if __name__ == "__main__":
    main()
