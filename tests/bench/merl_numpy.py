#!/usr/bin/env python3
"""merl_numpy.py - an independent numpy bake of the Torrance-Sparrow (1967)
BRDF into a MERL .binary table, for cross-checking and timing tsbrdf's C
baker (tests/bench/bake_speed.sh, tests/bench/compare_tables.py).

It shares no code with libtsbrdf. It is the formula of include/tsbrdf.h and
design.md sections 1 and 3 written as a numpy user would write it: float64,
vectorized over the whole 90 x 90 x 180 grid with broadcasting, no Python
loop over cells, and no separability tricks (F, G and the cosines are
evaluated per cell from the direction vectors, not tabulated per axis).

Grid (bin centres in index space):
    theta_h = ((i + 0.5) / 90)^2 * 90 deg, theta_d = (j + 0.5) deg,
    phi_d = (k + 0.5) deg
Inverse MERL mapping:
    h = (sin th_h, 0, cos th_h), d = (sin td cos pd, sin td sin pd, cos td),
    w_in = R_y(th_h) d, w_out = 2 (h . w_in) h - w_in
Model, per channel:
    rho = rho_d + s F(cos_d; n - ik) G D / (cos_i cos_o),
    D = exp(-(c alpha_deg)^2), alpha = theta_h,
    G = min(1, 2 cos_h cos_o / cos_d, 2 cos_h cos_i / cos_d),
    F = (|rs|^2 + |rp|^2) / 2 with numpy complex arithmetic,
    rho = 0 where cos_i <= 0 or cos_o < 0.
Stored value rho / scale (R 1/1500, G 1.15/1500, B 1.66/1500), planar R, G,
B, index phi_d + 180 (theta_d + 90 theta_h); file: int32 LE 90 90 180, then
float64 LE.

Channels with the same (n, k) share one Fresnel evaluation (as the model
promises; a numpy user would cache it too) - this only makes numpy faster.

Timing lines on stderr (machine-readable, "name value"):
    numpy_import_s       time to import numpy
    numpy_compute_s      median over --repeat of the bake (no file I/O)
    numpy_compute_min_s  minimum of the same
    numpy_compute_first_s  the first bake alone (a fresh process: its
                         arrays are page-faulted in; later bakes reuse the
                         heap and are faster, so with --repeat 1 this is
                         the one-shot cost, like one `tsbrdf bake`)
    numpy_write_s        writing the file (once; with --fsync, flushed to
                         the disk as tsbrdf's writer does)
    numpy_total_s        from the first line of this script to the end
                         (interpreter start-up not included)
"""
import time

_T0 = time.perf_counter()

import argparse  # noqa: E402
import os  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402

_T_IMPORT0 = time.perf_counter()
import numpy as np  # noqa: E402

_T_IMPORT = time.perf_counter() - _T_IMPORT0

NH, ND, NP = 90, 90, 180
SCALE = (1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0)


def fresnel(cos_d, n, k):
    """Unpolarized Fresnel reflectance from vacuum onto N = n - ik."""
    N = complex(n, -k)
    c = cos_d
    sin2 = 1.0 - c * c
    ct = np.sqrt(1.0 - sin2 / (N * N))  # complex cos of the refracted angle
    Nct = N * ct
    rs = (c - Nct) / (c + Nct)
    Nc = N * c
    rp = (Nc - ct) / (Nc + ct)
    return 0.5 * (np.abs(rs) ** 2 + np.abs(rp) ** 2)


def bake(c, n, k, rho_d, s, effects=("fresnel", "masking", "diffuse")):
    """The table as a (3, 90, 90, 180) float64 array of stored values."""
    deg = np.pi / 180.0
    th_h_deg = ((np.arange(NH) + 0.5) / NH) ** 2 * 90.0
    th_h = (th_h_deg * deg)[:, None, None]           # (90, 1, 1)
    th_d = ((np.arange(ND) + 0.5) * deg)[None, :, None]  # (1, 90, 1)
    ph_d = ((np.arange(NP) + 0.5) * deg)[None, None, :]  # (1, 1, 180)

    # Half vector h = (hx, 0, hz) and difference vector d.
    hx, hz = np.sin(th_h), np.cos(th_h)
    dx = np.sin(th_d) * np.cos(ph_d)
    dz = np.cos(th_d)

    # w_in = R_y(theta_h) d, over the whole grid (its y component is dy,
    # which no term needs).
    wi_x = hz * dx + hx * dz
    wi_z = hz * dz - hx * dx
    # w_out = 2 (h . w_in) h - w_in; only its z component is used (h has
    # no y component, so h . w_in needs only x and z).
    cos_d = hx * wi_x + hz * wi_z
    wo_z = 2.0 * cos_d * hz - wi_z

    cos_i = wi_z
    cos_o = wo_z
    cos_h = hz
    alpha_deg = th_h_deg[:, None, None]  # alpha = angle(h, z) = theta_h

    above = (cos_i > 0.0) & (cos_o >= 0.0)
    D = np.exp(-(c * alpha_deg) ** 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        if "masking" in effects:
            G = np.minimum(1.0, np.minimum(2.0 * cos_h * cos_o / cos_d,
                                           2.0 * cos_h * cos_i / cos_d))
        else:
            G = 1.0
        geom = G * D / (cos_i * cos_o)  # shared by the three channels

        table = np.empty((3, NH, ND, NP))
        F_cache = {}
        for ch in range(3):
            if "fresnel" in effects:
                key = (n[ch], k[ch])
                if key not in F_cache:
                    F_cache[key] = fresnel(cos_d, n[ch], k[ch])
                F = F_cache[key]
            else:
                F = 1.0
            rd = rho_d[ch] if "diffuse" in effects else 0.0
            rho = rd + s[ch] * F * geom
            np.divide(np.where(above, rho, 0.0), SCALE[ch], out=table[ch])
    return table


def write_merl(path, table, fsync=False):
    with open(path, "wb") as f:
        np.array([NH, ND, NP], dtype="<i4").tofile(f)
        table.astype("<f8", copy=False).tofile(f)
        if fsync:  # as tsbrdf's writer does, for a like-for-like timing
            f.flush()
            os.fsync(f.fileno())


def rgb(text):
    parts = [float(p) for p in text.split(",")]
    if len(parts) == 1:
        parts *= 3
    if len(parts) != 3:
        raise argparse.ArgumentTypeError("give V or R,G,B")
    return tuple(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--c", type=float, default=0.05,
                    help="facet slope constant, per degree (0.05)")
    ap.add_argument("--n", type=rgb, default=(0.769,) * 3)
    ap.add_argument("--k", type=rgb, default=(6.078,) * 3)
    ap.add_argument("--diffuse", type=rgb, default=(0.2,) * 3,
                    help="rho_d, 1/sr (0.2)")
    ap.add_argument("--specular", type=rgb, default=((2.0 / 3.0) * 0.2,) * 3,
                    help="absolute s, 1/sr ((2/3) * 0.2)")
    ap.add_argument("--effects", default="fresnel,masking,diffuse",
                    help="comma list of fresnel, masking, diffuse, or none")
    ap.add_argument("-o", "--output", help="write the MERL table here")
    ap.add_argument("--fsync", action="store_true",
                    help="fsync the file before closing it (as tsbrdf does)")
    ap.add_argument("--repeat", type=int, default=1,
                    help="bake N times, report the median compute time")
    a = ap.parse_args()
    effects = () if a.effects == "none" else tuple(a.effects.split(","))
    for e in effects:
        if e not in ("fresnel", "masking", "diffuse"):
            ap.error("unknown effect %r" % e)
    if a.repeat < 1:
        ap.error("--repeat must be >= 1")

    times = []
    table = None
    for _ in range(a.repeat):
        table = None  # free the previous table before the next bake
        t = time.perf_counter()
        table = bake(a.c, a.n, a.k, a.diffuse, a.specular, effects)
        times.append(time.perf_counter() - t)
    t_write = 0.0
    if a.output:
        t = time.perf_counter()
        write_merl(a.output, table, a.fsync)
        t_write = time.perf_counter() - t
    err = sys.stderr
    print("numpy_import_s %.6f" % _T_IMPORT, file=err)
    print("numpy_compute_s %.6f" % statistics.median(times), file=err)
    print("numpy_compute_min_s %.6f" % min(times), file=err)
    print("numpy_compute_first_s %.6f" % times[0], file=err)
    print("numpy_write_s %.6f" % t_write, file=err)
    print("numpy_total_s %.6f" % (time.perf_counter() - _T0), file=err)
    return 0


if __name__ == "__main__":
    sys.exit(main())
