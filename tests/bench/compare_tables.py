#!/usr/bin/env python3
"""compare_tables.py - compare two MERL .binary tables channel by channel.

    python3 tests/bench/compare_tables.py A.binary B.binary [--tol 1e-12]

Checks that both files are MERL tables (34,992,012 bytes, header int32 LE
90 90 180), then reports per channel R, G, B:
  - cells where either table is nonzero, and how many of them are
    nonzero in one table but zero in the other ("zero-ness differs");
  - max and RMS relative difference |a - b| / max(|a|, |b|) over the cells
    where either is nonzero (a zero-ness mismatch counts as 1), with the
    bin (theta_h, theta_d, phi_d) and both values of the worst cell;
  - the same max over the cells where both are nonzero;
  - non-finite values, if any.
Two correct double-precision bakes need not agree to 1e-12 everywhere:
with masking off, rho = s F D / (cos_i cos_o) and at bins just above the
horizon cos_o is a difference of nearly equal terms (at bin (89, 12, 94)
cos_o = 1.2e-5 from terms of 0.017), so the last-ulp rounding of the
bin-centre angles is amplified ~1000 times; there both tsbrdf and
merl_numpy.py are ~5e-12 from the exact value. With masking on (the
default), G / cos_o cancels that factor and the tables agree to ~1e-14.
Use --tol 1e-10 for masking-off tables.

Exit status: 0 if every channel's max relative difference is <= --tol,
1 if not, 2 if a file cannot be read or is not a MERL table.
"""
import argparse
import os
import sys

import numpy as np

NH, ND, NP = 90, 90, 180
CELLS = NH * ND * NP
SIZE = 12 + 8 * 3 * CELLS
NAMES = ("R", "G", "B")


def read_merl(path):
    try:
        size = os.path.getsize(path)
    except OSError as e:
        raise ValueError("cannot read %s: %s" % (path, e.strerror))
    if size != SIZE:
        raise ValueError("%s: %d bytes, a MERL table has %d" %
                         (path, size, SIZE))
    with open(path, "rb") as f:
        header = np.fromfile(f, dtype="<i4", count=3)
        if header.tolist() != [NH, ND, NP]:
            raise ValueError("%s: header %s, expected [90, 90, 180]" %
                             (path, header.tolist()))
        data = np.fromfile(f, dtype="<f8", count=3 * CELLS)
    if data.size != 3 * CELLS:
        raise ValueError("%s: short read" % path)
    return data.reshape(3, CELLS)


def bin_of(index):
    i, rest = divmod(int(index), ND * NP)
    j, k = divmod(rest, NP)
    return i, j, k


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--tol", type=float, default=1e-12,
                    help="largest max relative difference accepted (1e-12)")
    args = ap.parse_args()
    try:
        ta, tb = read_merl(args.a), read_merl(args.b)
    except ValueError as e:
        print("compare_tables: %s" % e, file=sys.stderr)
        return 2

    print("compare %s %s (tol %g)" % (args.a, args.b, args.tol))
    print("channel  nonzero_cells  zeroness_differs  max_rel_diff  "
          "rms_rel_diff  max_rel_both_nonzero  worst_bin(th_h,th_d,ph_d)  "
          "a  b")
    worst = 0.0
    ok = True
    for ch in range(3):
        a, b = ta[ch], tb[ch]
        bad = ~np.isfinite(a) | ~np.isfinite(b)
        if bad.any():
            print("  %s: %d non-finite cells" % (NAMES[ch], int(bad.sum())))
            ok = False
        either = (a != 0) | (b != 0)
        both = (a != 0) & (b != 0)
        differs = int(np.count_nonzero(either & ~both))
        with np.errstate(invalid="ignore", divide="ignore"):
            rel = np.abs(a - b) / np.maximum(np.abs(a), np.abs(b))
        rel = np.where(either, rel, 0.0)
        n_either = int(np.count_nonzero(either))
        if n_either:
            at = int(np.nanargmax(rel))
            mx = float(rel[at])
            rms = float(np.sqrt(np.sum(rel[either] ** 2) / n_either))
        else:
            at, mx, rms = 0, 0.0, 0.0
        mx_both = float(np.max(rel[both])) if both.any() else 0.0
        worst = max(worst, mx)
        print("  %s  %13d  %16d  %12.3e  %12.3e  %20.3e  %-26s  %.17g  %.17g"
              % (NAMES[ch], n_either, differs, mx, rms, mx_both,
                 "(%d,%d,%d)" % bin_of(at), a[at], b[at]))
    if worst > args.tol:
        ok = False
    print("max_rel_diff %.3e -> %s" % (worst, "OK" if ok else "FAIL"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
