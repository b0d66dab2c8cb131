#!/usr/bin/env python3
"""How much room the water's particles take, snapshot by snapshot.

For each snapshot of an mps2d run (the HDF5 file the run writes) it prints:
- the water's level: the median over l0-wide columns, inside the ranges
  given by --level, of the highest fluid particle plus l0/2;
- the mean Voronoi area of the fluid particles inside --box, in l0^2 (the
  cells are built with every particle, walls and dummies included, so a cell
  next to a wall is closed by it). 1 is the start's square lattice; 1.013
  means the water there takes 1.3 % more room than it started with;
- their number density (eq 5, the linear kernel with re = --re l0) and the
  number density the same arrangement has at the nominal density, that is
  with the kernel radius stretched by sqrt(area) (docs/pressure/measurements.md, "The water's volume, and the
  lattice n0 is taken on"). A square lattice has 9.013 at re = 3.1 l0, a hexagonal one 9.153;
- the mean count of neighbours within 1.25 sqrt(area) l0: 4 on a square
  lattice, 6 on a hexagonal one;
- the fluid particles per l0^2 in the layers 0-1 l0 and 1-2 l0 below the
  level, over the --level columns (1 on the start lattice; the Dirichlet top
  row crowds to 1.5-1.7: docs/pressure.md);
- the fluid particles eq 13 marks as free surface, how many of them lie more
  than 2 l0 under the level (anywhere in x), and the rms speed of the marked
  and of the other fluid particles [m/s] (the solved surface's thin layers
  mark submerged particles, and it jitters: docs/pressure/measurements.md,
  "What holds the top row down, and a solved free surface").

Needs numpy, h5py and scipy (Debian: python3-numpy python3-h5py python3-scipy);
run it under /usr/bin/python3. Example, from docs/pressure.md:
  /usr/bin/python3 studies/water_arrangement.py --l0 0.005 \
      --box 0.05,0.65,0.03,0.2 --level 0.03,0.17 --level 0.53,0.67 out/still_water.h5
"""
import argparse
import sys

import numpy as np


def pair(text, n, what):
    try:
        v = [float(s) for s in text.split(',')]
    except ValueError:
        v = []
    if len(v) != n or any(b <= a for a, b in zip(v[0::2], v[1::2])):
        sys.exit('water_arrangement.py: %s %r: expected %d comma-separated numbers, each range increasing' % (what, text, n))
    return v


def polygon_area(v):
    x, y = v[:, 0], v[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('files', nargs='+', help="a run's HDF5 file(s)")
    ap.add_argument('--l0', type=float, required=True, help='particle spacing [m]')
    ap.add_argument('--re', type=float, default=3.1, help='number-density radius [l0] (solver.re_number_density)')
    ap.add_argument('--box', required=True, help='x0,x1,y0,y1 [m]: the interior region measured')
    ap.add_argument('--level', action='append', default=[], help='x0,x1 [m]: columns for the level (repeatable)')
    a = ap.parse_args()
    if not a.l0 > 0 or not a.re > 0:
        sys.exit('water_arrangement.py: --l0 and --re must be positive')
    try:
        import h5py
        from scipy.spatial import Voronoi
    except ImportError as e:
        sys.exit('water_arrangement.py: %s (Debian: apt-get install python3-h5py python3-scipy)' % e)
    l0, re = a.l0, a.re * a.l0
    box = pair(a.box, 4, '--box')
    levels = [pair(s, 2, '--level') for s in a.level]

    for fn in a.files:
        try:
            f = h5py.File(fn, 'r')
            snaps = f['snapshots']
        except (OSError, KeyError) as e:
            sys.exit('water_arrangement.py: %s: not an mps2d run file with snapshots (%s)' % (fn, e))
        print(fn)
        print('%8s %10s %10s %10s %12s %12s %8s %9s %9s %8s %8s %10s %10s' % (
            't [s]', 'level [m]', 'area/l0^2', 'n', 'n nominal', 'neighbours', 'count', 'layer 1', 'layer 2',
            'surface', 'deep', 'rms surf', 'rms other'))
        for k in snaps:
            s = snaps[k]
            P = s['position'][:]
            fluid = s['kind'][:] == 0
            x, y = P[:, 0], P[:, 1]
            lv = []
            below = []  # per range: the depths of its fluid particles under its level, and its width
            for x0, x1 in levels:
                in_range = fluid & (x >= x0) & (x < x1)
                columns = (y[fluid & (x >= c) & (x < c + l0)] for c in np.arange(x0, x1 - 1e-9 * l0, l0))
                tops = [col.max() for col in columns if col.size]
                if tops:
                    lv.append(np.median(tops) + 0.5 * l0)
                    below.append((lv[-1] - y[in_range], x1 - x0))
            # Particles per l0^2 in the layers 0-1 and 1-2 l0 under the level.
            layers = ['%9.2f' % (sum(np.count_nonzero((d >= k * l0) & (d < (k + 1) * l0)) for d, _ in below) * l0 /
                                 sum(w for _, w in below)) if below else '%9s' % '-' for k in (0, 1)]
            inside = np.nonzero(fluid & (x > box[0]) & (x < box[1]) & (y > box[2]) & (y < box[3]))[0]
            if len(inside) == 0:
                sys.exit('water_arrangement.py: %s, snapshot %s: no fluid particle inside --box %s' % (fn, k, a.box))
            vor = Voronoi(P)
            areas = []
            for i in inside:
                reg = vor.regions[vor.point_region[i]]
                if reg and -1 not in reg:
                    areas.append(polygon_area(vor.vertices[reg]))
            area = np.mean(areas) / l0**2
            # Number density, as measured and with the radius stretched to the nominal density.
            rs = re * np.sqrt(area)
            n = nn = cnt = 0.0
            m = 0
            far = inside[(x[inside] > box[0] + re) & (x[inside] < box[1] - re) &
                         (y[inside] > box[2] + re) & (y[inside] < box[3] - re)]
            near_all = np.nonzero(fluid)[0]
            X = P[near_all]
            for i in far:
                d = np.hypot(X[:, 0] - x[i], X[:, 1] - y[i])
                d = d[(d > 1e-12 * l0) & (d < max(re, rs))]
                n += np.sum(np.clip(1.0 - d / re, 0.0, None))
                nn += np.sum(np.clip(1.0 - d / rs, 0.0, None))
                cnt += np.count_nonzero(d < 1.25 * l0 * np.sqrt(area))
                m += 1
            if m == 0:
                sys.exit('water_arrangement.py: --box %s is too small: no particle is re from its edges' % a.box)
            # The free surface eq 13 marked, and the speeds.
            marked = fluid & (s['free_surface'][:] != 0)
            deep = '%8d' % np.count_nonzero(marked & (y < np.mean(lv) - 2.0 * l0)) if lv else '%8s' % '-'
            speed = np.hypot(s['velocity'][:, 0], s['velocity'][:, 1])
            rms = ['%10.4f' % np.sqrt(np.mean(speed[sel] ** 2)) if np.any(sel) else '%10s' % '-'
                   for sel in (marked, fluid & ~marked)]
            print('%8.3f %10s %10.4f %10.4f %12.4f %12.2f %8d %s %s %8d %s %s %s' % (
                s.attrs['time'], '%.5f' % np.mean(lv) if lv else '-', area, n / m, nn / m, cnt / m, len(areas),
                layers[0], layers[1], np.count_nonzero(marked), deep, rms[0], rms[1]))


if __name__ == '__main__':
    main()
