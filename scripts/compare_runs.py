#!/usr/bin/env python3
"""Compare two mps2d run folders number for number.

    compare_runs.py RUN_A RUN_B

Every file of RUN_A must exist in RUN_B. CSV and XDMF files must be
byte-identical; in HDF5 files every dataset must hold the same bytes and every
attribute the same value, except the ones that record the run rather than its
results (command_line, wall_seconds, write_seconds, version). Prints one line
per difference and exits 1 if there is any, 0 if the runs are identical.
Needs h5py and numpy (Debian: python3-h5py; run with /usr/bin/python3).
"""
import os
import sys

import h5py
import numpy as np

VOLATILE = {"command_line", "wall_seconds", "write_seconds", "version"}


def same_value(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.dtype == object or b.dtype == object:  # strings: compare the values, not the pointers
            return a.shape == b.shape and a.tolist() == b.tolist()
        return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
    return a == b


def compare_h5(pa, pb, report):
    with h5py.File(pa, "r") as a, h5py.File(pb, "r") as b:
        names_a, names_b = [], []
        a.visit(names_a.append)
        b.visit(names_b.append)
        for name in sorted(set(names_a) ^ set(names_b)):
            report(f"{pa}: /{name} is in only one of the two files")
        for name in [""] + sorted(set(names_a) & set(names_b)):
            oa, ob = (a, b) if name == "" else (a[name], b[name])
            if isinstance(oa, h5py.Dataset):
                da, db = oa[()], ob[()]
                if not same_value(np.asarray(da), np.asarray(db)):
                    report(f"{pa}: dataset /{name} differs")
            for key in sorted(set(oa.attrs) | set(ob.attrs)):
                if key in VOLATILE:
                    continue
                if key not in oa.attrs or key not in ob.attrs:
                    report(f"{pa}: attribute /{name}@{key} is in only one of the two files")
                elif not same_value(oa.attrs[key], ob.attrs[key]):
                    report(f"{pa}: attribute /{name}@{key} differs")


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    run_a, run_b = argv[1], argv[2]
    differences = []
    report = differences.append
    files = sorted(f for f in os.listdir(run_a) if not f.startswith("."))
    if not files:
        report(f"{run_a}: no output files")
    for f in files:
        pa, pb = os.path.join(run_a, f), os.path.join(run_b, f)
        if not os.path.exists(pb):
            report(f"{pb}: missing")
        elif f.endswith(".h5"):
            compare_h5(pa, pb, report)
        else:
            with open(pa, "rb") as fa, open(pb, "rb") as fb:
                if fa.read() != fb.read():
                    report(f"{pa}: bytes differ from {pb}")
    for d in differences:
        print(d)
    print(f"{run_a} vs {run_b}: " + ("identical" if not differences else f"{len(differences)} differences"))
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
