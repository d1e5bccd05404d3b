#!/usr/bin/env python3
"""drjit_batch.py BUILD [PAIRS [ROUNDS]] - tsb_eval_n against Dr.Jit's LLVM backend.

A benchmark, not a test: it measures and asserts nothing.

On PAIRS random direction pairs (default 10^6; both directions uniform in
solid angle over the upper hemisphere, numpy, fixed seed) and for the
presets paper-al and gold (their constants read from the library, so they
cannot drift), it times
  - tsb_eval_n of BUILD/libtsbrdf.so through ctypes, one call on one
    thread, and the same pairs split in two halves on two Python threads
    (ctypes releases the GIL); and tsb_eval_soa the same way, on the
    components as arrays of their own, as Dr.Jit takes them (its values
    must be tsb_eval_n's to the last bit, or the script stops);
  - eq. (12) written plainly in Dr.Jit, LLVM backend, Float64, on 1 and 2
    threads (drjit.set_thread_count): normalize, h = (w_i + w_o) / |.|,
    alpha = acos(h.z), cos psi' = w_i . h, D = exp(-(c alpha_deg)^2),
    G = min(1, 2 cos_h cos_th / cos_d, 2 cos_h cos_psi / cos_d) (Blinn's
    form, equal to Table I), F the unpolarized conductor Fresnel of
    src/core/fresnel.c, rho = rho_d + s F G D / (cos psi cos th), once per
    distinct (n, k) for F; also with alpha = atan2(|h_xy|, h_z).
Every evaluator runs once in each of ROUNDS (11) rounds, back to back
(which goes first rotating; each timed call right after an untimed one of
its own), so that the ratios are taken within a round: on a shared
machine the rates drift by tens of per cent from one minute to the next.
A Dr.Jit call includes tracing the expression, launching the kernel and
waiting for it (drjit.eval + drjit.sync_thread);
the first call, which compiles the kernel (or loads it from Dr.Jit's disk
cache), is reported apart. It prints the medians over the rounds of
millions of evaluations per second of wall time and per second of process
CPU time (all threads: a per-core rate), the median and quartiles of the
per-round ratio of tsb_eval_n's speed to each evaluator's on one thread,
Dr.Jit's relative difference from tsb_eval_n (max and median over all
channels) and the load average (`uptime`) at start and end.

Run it with a Python that has drjit and numpy, for instance the venv of
tests/io/rgl_mitsuba.py:

    BUILD/venv/bin/python tests/bench/drjit_batch.py BUILD [PAIRS [ROUNDS]]

Run by any other Python it creates BUILD/venv the way rgl_mitsuba.py does
(drjit and numpy from PyPI; reused if it exists) and runs itself there.
DRJIT_LIBLLVM_PATH is set to Debian's libLLVM 19 (apt-get install
libllvm19) unless already set. BUILD may also be the library file itself.
"""
import ctypes
import os
import statistics
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from pyenv import ensure_venv, find_llvm19  # noqa: E402

RUNS = 11
SEED = 20260112
MATERIALS = ("paper-al", "gold")
DEG = 3.141592653589793 / 180.0


def log(*a):
    print(*a, flush=True)


def paths(arg):
    """(build directory, library file) from BUILD or the library's path."""
    if os.path.isfile(arg):
        return os.path.dirname(os.path.abspath(arg)) or ".", arg
    return arg, os.path.join(arg, "libtsbrdf.so")


def uptime():
    try:
        return subprocess.check_output(["uptime"], text=True).strip()
    except (OSError, subprocess.CalledProcessError):
        return "load average: %.2f, %.2f, %.2f" % os.getloadavg()


# ---------------------------------------------------------------- library

class Material(ctypes.Structure):
    _fields_ = [("c", ctypes.c_double), ("n", ctypes.c_double * 3),
                ("k", ctypes.c_double * 3), ("rho_d", ctypes.c_double * 3),
                ("s", ctypes.c_double * 3), ("effects", ctypes.c_uint)]


class Lobes(ctypes.Structure):
    _fields_ = [("spec", ctypes.c_int), ("diff", ctypes.c_int), ("fresnel", ctypes.c_int),
                ("ws0", ctypes.c_double), ("wd", ctypes.c_double), ("F0", ctypes.c_double),
                ("k2", ctypes.c_double), ("inv_k", ctypes.c_double), ("T", ctypes.c_double),
                ("KT", ctypes.c_double)]


FRESNEL_PIECES, FRESNEL_TERMS = 20, 12  # TSB_FRESNEL_PIECES, TSB_FRESNEL_TERMS


class FresnelTable(ctypes.Structure):
    _fields_ = [("n", ctypes.c_double), ("k", ctypes.c_double), ("err", ctypes.c_double),
                ("piece", ctypes.c_double * (FRESNEL_TERMS + 2) * FRESNEL_PIECES)]


class Model(ctypes.Structure):
    """tsb_model of tsbrdf.h 0.2 (its size is part of the ABI: a model
    made by the library is written whole)."""
    _fields_ = [("mat", Material), ("path", ctypes.c_int), ("norm", ctypes.c_double),
                ("fresnel_src", ctypes.c_int * 3), ("lobes", Lobes),
                ("fresnel", FresnelTable * 3)]


FRESNEL, MASKING, DIFFUSE = 1, 2, 4


def load_library(path):
    lib = ctypes.CDLL(os.path.abspath(path))
    lib.tsb_version.restype = ctypes.c_char_p
    if not lib.tsb_version().startswith(b"0.2."):
        raise SystemExit("%s is libtsbrdf %s; this script's tsb_model is 0.2's"
                         % (path, lib.tsb_version().decode()))
    lib.tsb_preset_find.restype = ctypes.c_void_p
    lib.tsb_preset_find.argtypes = [ctypes.c_char_p]
    lib.tsb_preset_material.argtypes = [ctypes.c_void_p, ctypes.POINTER(Material)]
    lib.tsb_model_init.argtypes = [ctypes.POINTER(Model), ctypes.POINTER(Material),
                                   ctypes.c_int]
    lib.tsb_eval_n.argtypes = [ctypes.POINTER(Model), ctypes.c_size_t, ctypes.c_void_p,
                               ctypes.c_void_p, ctypes.c_void_p]
    lib.tsb_eval_soa.argtypes = [ctypes.POINTER(Model), ctypes.c_size_t, ctypes.c_void_p,
                                 ctypes.c_void_p, ctypes.c_void_p]
    return lib


def make_model(lib, name):
    preset = lib.tsb_preset_find(name.encode())
    if not preset:
        raise SystemExit("no preset %s in the library" % name)
    model, mat = Model(), Material()
    if lib.tsb_preset_material(preset, ctypes.byref(mat)) != 0 or \
            lib.tsb_model_init(ctypes.byref(model), ctypes.byref(mat), 0) != 0:
        raise SystemExit("cannot make the model of %s" % name)
    return model


def eval_n(lib, model, wi, wo, rho, lo=0, hi=None):
    """tsb_eval_n on pairs lo..hi-1 of the (N, 3) arrays, into rho (N, 3)."""
    hi = len(wi) if hi is None else hi
    stride = wi.strides[0]
    st = lib.tsb_eval_n(ctypes.byref(model), hi - lo, wi.ctypes.data + lo * stride,
                        wo.ctypes.data + lo * stride, rho.ctypes.data + lo * rho.strides[0])
    if st != 0:
        raise SystemExit("tsb_eval_n returned status %d" % st)


def eval_soa(lib, model, wi, wo, rho, lo=0, hi=None):
    """tsb_eval_soa on pairs lo..hi-1 of the lists of three contiguous
    arrays wi, wo (components) and rho (channels)."""
    hi = len(wi[0]) if hi is None else hi

    def ptrs(arrays):
        return (ctypes.c_void_p * 3)(*(a.ctypes.data + lo * a.strides[0] for a in arrays))
    st = lib.tsb_eval_soa(ctypes.byref(model), hi - lo, ptrs(wi), ptrs(wo), ptrs(rho))
    if st != 0:
        raise SystemExit("tsb_eval_soa returned status %d" % st)


def eval_threads(fn, lib, model, wi, wo, rho, threads):
    """fn (eval_n or eval_soa) on the pairs cut in `threads` parts, each
    on a Python thread of its own (ctypes releases the GIL)."""
    n = len(wi[0]) if isinstance(wi, list) else len(wi)
    cuts = [n * t // threads for t in range(threads + 1)]
    ts = [threading.Thread(target=fn, args=(lib, model, wi, wo, rho, a, b))
          for a, b in zip(cuts, cuts[1:])]
    for t in ts:
        t.start()
    for t in ts:
        t.join()


# ---------------------------------------------------------------- Dr.Jit

def fresnel(dr, cos_i, n, k):
    """tsb_fresnel of src/core/fresnel.c with selects for branches."""
    if n == 1.0 and k == 0.0:
        return dr.zeros(type(cos_i), dr.width(cos_i))
    c = dr.clip(cos_i, 0.0, 1.0)
    s2 = (1.0 - c) * (1.0 + c)
    t0 = ((n - 1.0) * (n + 1.0) - k * k) + c * c
    a2b2 = dr.sqrt(t0 * t0 + 4.0 * n * n * k * k)
    first_a = t0 >= 0.0
    ra = dr.sqrt(0.5 * (a2b2 + t0))
    rb = dr.sqrt(0.5 * (a2b2 - t0))
    a = dr.select(first_a, ra, dr.select(rb > 0.0, n * k / rb, 0.0))
    b = dr.select(first_a, dr.select(ra > 0.0, n * k / ra, 0.0), rb)
    ap, b2 = a + c, b * b
    near = (a >= 0.5 * c) & (a <= 2.0 * c) & (ap > 0.0)
    am = dr.select(near, ((n - 1.0) * (n + 1.0) - k * k + b2) / ap, a - c)
    rs_den = ap * ap + b2
    rs = dr.select(rs_den > 0.0, (am * am + b2) / rs_den, 1.0)
    u, v, bc2 = a * c - s2, a * c + s2, b2 * c * c
    rp_den = v * v + bc2
    rp = dr.select(rp_den > 0.0, rs * (u * u + bc2) / rp_den, rs)
    return 0.5 * (rs + rp)


def drjit_rho(dr, mat, wi, wo, alpha_form):
    """rho of eq. (12), the plain formula, channels R, G, B (Float64 each)."""
    wi = dr.normalize(wi)
    wo = dr.normalize(wo)
    h = dr.normalize(wi + wo)
    cos_i, cos_o, cos_h = wi.z, wo.z, h.z
    cos_d = dr.dot(wi, h)
    if alpha_form == "atan2":
        alpha = dr.atan2(dr.sqrt(h.x * h.x + h.y * h.y), h.z)
    else:
        alpha = dr.acos(dr.clip(cos_h, -1.0, 1.0))
    t = (mat.c / DEG) * alpha  # c alpha_deg
    D = dr.exp(-t * t)
    if mat.effects & MASKING:
        m = 2.0 * cos_h / cos_d
        G = dr.minimum(1.0, dr.minimum(m * cos_o, m * cos_i))
    else:
        G = 1.0
    spec = G * D / (cos_i * cos_o)
    above = (cos_i > 0.0) & (cos_o >= 0.0)
    F = {}
    out = []
    for ch in range(3):
        nk = (mat.n[ch], mat.k[ch])
        if nk not in F:
            F[nk] = fresnel(dr, cos_d, *nk) if mat.effects & FRESNEL else 1.0
        rd = mat.rho_d[ch] if mat.effects & DIFFUSE else 0.0
        out.append(dr.select(above, rd + mat.s[ch] * F[nk] * spec, 0.0))
    return out


class LongDouble:
    """Stands in for drjit in drjit_rho: one pair in numpy's long double
    (x87 extended, 11 more bits), to say which evaluator is off where they
    differ most."""

    class Vec:
        def __init__(self, x, y, z):
            self.x, self.y, self.z = x, y, z

        def __add__(self, o):
            return LongDouble.Vec(self.x + o.x, self.y + o.y, self.z + o.z)

    def __init__(self, np):
        self.np = np
        self.sqrt, self.exp, self.acos = np.sqrt, np.exp, np.arccos
        self.atan2, self.minimum, self.select = np.arctan2, np.minimum, np.where

    def vec(self, v):
        return self.Vec(*(self.np.longdouble(c) for c in v))

    def clip(self, x, lo, hi):
        return self.np.clip(x, self.np.longdouble(lo), self.np.longdouble(hi))

    def dot(self, a, b):
        return a.x * b.x + a.y * b.y + a.z * b.z

    def normalize(self, v):
        r = self.sqrt(self.dot(v, v))
        return self.Vec(v.x / r, v.y / r, v.z / r)

    def zeros(self, t, n):
        return self.np.longdouble(0.0)

    def width(self, x):
        return 1


# ---------------------------------------------------------------- timing

def rounds(fns, runs):
    """Wall and process CPU seconds of every call of each of fns, run back
    to back in each of `runs` rounds (which goes first rotating), so that
    their ratios can be taken within a round: on a shared machine the rate
    drifts by tens of per cent between minutes, more than the ratios here.
    Each timed call follows an untimed one of the same fn: in a rotation
    the same fn always follows the same other one, and which one it was
    (a Dr.Jit kernel or not) moved tsb_eval_n's ratio to tsb_eval_soa from
    0.76 to 0.98 on a Zen 5.
    For each fn, a list of (wall, cpu), one per round."""
    out = [[] for _ in fns]
    for r in range(runs):
        for j in range(len(fns)):
            i = (j + r) % len(fns)
            fns[i]()
            w0, c0 = time.perf_counter(), time.process_time()
            fns[i]()
            out[i].append((time.perf_counter() - w0, time.process_time() - c0))
    return out


def median_of(times, part):
    return statistics.median(t[part] for t in times)


def ratio_quartiles(base, other):
    """Median and quartiles of the per-round ratios of other's wall time to
    base's: base's speed over other's."""
    r = sorted(o[0] / b[0] for b, o in zip(base, other))
    q = statistics.quantiles(r, n=4) if len(r) > 1 else [r[0]] * 3
    return q[1], q[0], q[2]


def rel_diff(np, mat, got, ref, wi, wo):
    """(max, median) relative difference over all channels, and a line on
    the pair with the max (where it is, and how far each evaluator is there
    from the same formula in long double) and on how many values differ by
    more than 1e-14."""
    r = np.abs(got - ref) / np.where(ref > 0.0, ref, 1.0)
    j = np.unravel_index(np.argmax(r), r.shape)[0]
    s = wi[j] + wo[j]
    alpha = np.degrees(np.arctan2(np.hypot(s[0], s[1]), s[2]))
    ld = LongDouble(np)
    exact = np.array(drjit_rho(ld, mat, ld.vec(wi[j]), ld.vec(wo[j]), "atan2"),
                     dtype=np.longdouble)

    def off(v):
        return float(np.max(np.abs(v.astype(np.longdouble) - exact) / exact))
    note = ("worst pair: cos psi %.3g, cos th %.3g, |w_i + w_o| %.3g, alpha %.2f deg; "
            "there, from long double: tsb_eval_n %.2e, Dr.Jit %.2e; "
            "%d of %d values differ by more than 1e-14" %
            (wi[j, 2], wo[j, 2], np.linalg.norm(s), alpha, off(ref[j]), off(got[j]),
             int((r > 1e-14).sum()), r.size))
    return float(r.max()), float(np.median(r)), note


def llvm_target(hist):
    """'<8 x double>, znver3' from the IR of a kernel in the history."""
    import re
    ir = hist[0]["ir"].getvalue() if hist else ""
    width = sorted(set(re.findall(r"<(\d+) x double>", ir)), key=int)
    cpu = re.findall(r'"target-cpu"="([^"]*)"', ir)
    return "%s x double, target-cpu %s" % ("/".join(width) or "?", cpu[0] if cpu else "?")


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        log(__doc__)
        return 2
    build, libpath = paths(argv[1])
    n = int(float(argv[2])) if len(argv) > 2 else 1000000
    runs = int(argv[3]) if len(argv) > 3 else RUNS
    if "DRJIT_LIBLLVM_PATH" not in os.environ:
        llvm = find_llvm19()
        if llvm is None:
            log("no libLLVM 19 found (apt-get install libllvm19); "
                "Dr.Jit's LLVM backend cannot run")
            return 1
        os.environ["DRJIT_LIBLLVM_PATH"] = llvm
    try:
        import drjit as dr
        import numpy as np
    except ImportError as e:
        py = None if os.environ.get("TSB_DRJIT_BATCH_VENV") else ensure_venv(build, ["drjit", "numpy"], log)
        if py is None:
            log("cannot import drjit and numpy (%s)" % e)
            return 1
        os.environ["TSB_DRJIT_BATCH_VENV"] = py  # once: no loop
        os.execv(py, [py, os.path.abspath(__file__)] + argv[1:])
    from drjit.llvm import Array3f64, Float64

    load0 = uptime()
    lib = load_library(libpath)
    if not dr.has_backend(dr.JitBackend.LLVM):
        log("Dr.Jit's LLVM backend is not available (DRJIT_LIBLLVM_PATH=%s)" %
            os.environ["DRJIT_LIBLLVM_PATH"])
        return 1
    log("libtsbrdf %s (%s); drjit %s, LLVM %s (%s), numpy %s, Python %s" %
        (lib.tsb_version().decode(), libpath, dr.__version__,
         ".".join(map(str, dr.detail.llvm_version())), os.environ["DRJIT_LIBLLVM_PATH"],
         np.__version__, sys.version.split()[0]))
    log("%d pairs, medians of %d rounds (every evaluator once a round, back to back); "
        "start: %s" % (n, runs, load0))

    rng = np.random.default_rng(SEED)

    def dirs():
        z = rng.random(n)
        ph = rng.uniform(0.0, 2.0 * np.pi, n)
        r = np.sqrt(1.0 - z * z)
        return np.ascontiguousarray(np.stack([r * np.cos(ph), r * np.sin(ph), z], axis=1))
    wi, wo = dirs(), dirs()
    dwi = Array3f64(Float64(wi[:, 0]), Float64(wi[:, 1]), Float64(wi[:, 2]))
    dwo = Array3f64(Float64(wo[:, 0]), Float64(wo[:, 1]), Float64(wo[:, 2]))
    dr.eval(dwi, dwo)
    dr.sync_thread()

    # tsb_eval_soa's layout: the components and channels as arrays of their own
    swi = [np.ascontiguousarray(wi[:, c]) for c in range(3)]
    swo = [np.ascontiguousarray(wo[:, c]) for c in range(3)]

    dr.set_flag(dr.JitFlag.KernelHistory, True)
    variants = ("acos", "atan2")
    target = None
    rows = []
    for name in MATERIALS:
        model = make_model(lib, name)
        ref = np.empty((n, 3))
        eval_n(lib, model, wi, wo, ref)  # warm-up
        got2 = np.empty((n, 3))
        soa = [np.empty(n) for _ in range(3)]
        eval_soa(lib, model, swi, swo, soa)
        if not np.array_equal(np.stack(soa, axis=1), ref):
            raise SystemExit("tsb_eval_soa's values are not tsb_eval_n's")
        lib_fns = [("tsb_eval_n (ctypes)",
                    lambda: eval_n(lib, model, wi, wo, ref),
                    lambda: eval_threads(eval_n, lib, model, wi, wo, got2, 2)),
                   ("tsb_eval_soa (ctypes)",
                    lambda: eval_soa(lib, model, swi, swo, soa),
                    lambda: eval_threads(eval_soa, lib, model, swi, swo, soa, 2))]
        dr_fns, firsts = [], []
        for form in variants:
            def run(form=form):
                out = drjit_rho(dr, model.mat, dwi, dwo, form)
                dr.eval(out)
                dr.sync_thread()
                return out
            dr.set_thread_count(1)
            dr.kernel_history()  # clears it
            w0 = time.perf_counter()
            out = run()
            first = time.perf_counter() - w0
            hist = [k for k in dr.kernel_history() if k["size"] == n]
            got = np.stack([np.array(o) for o in out], axis=1)
            del out
            compiled = "; ".join("%s codegen %.1f ms, LLVM %.1f ms, run %.1f ms" %
                                 ("disk cache" if k["cache_disk"] else
                                  "memory cache" if k["cache_hit"] else "compiled",
                                  k["codegen_time"], k["backend_time"],
                                  k["execution_time"]) for k in hist)
            diff = rel_diff(np, model.mat, got, ref, wi, wo)
            dr_fns.append(run)
            firsts.append((form, first, diff, compiled + "\n    " + diff[2]))
            target = target or llvm_target(hist)
        # one thread, then two: every evaluator once a round
        dr.set_thread_count(1)
        t1 = rounds([f[1] for f in lib_fns] + dr_fns, runs)
        dr.set_thread_count(2)
        t2 = rounds([f[2] for f in lib_fns] + dr_fns, runs)
        for i, (what, _, _) in enumerate(lib_fns):
            rows.append((name, what, t1[i], t2[i], None, None, None,
                         ratio_quartiles(t1[0], t1[i])))
        for j, (form, first, diff, compiled) in enumerate(firsts):
            i = len(lib_fns) + j
            rows.append((name, "Dr.Jit Float64, " + form, t1[i], t2[i], first, diff,
                         compiled, ratio_quartiles(t1[0], t1[i])))

    log("")
    log("| material | evaluator | 1 thread M/s wall / cpu | 2 threads M/s wall / cpu | "
        "tsb_eval_n speed / its, 1 thread (quartiles) | first call | max rel diff | "
        "median rel diff |")
    log("|---|---|---:|---:|---:|---:|---:|---:|")
    for name, what, t1, t2, first, diff, _, ratio in rows:
        log("| %s | %s | %.1f / %.1f | %.1f / %.1f | %.3f (%.3f-%.3f) | %s | %s | %s |" %
            (name, what, n / median_of(t1, 0) * 1e-6, n / median_of(t1, 1) * 1e-6,
             n / median_of(t2, 0) * 1e-6, n / median_of(t2, 1) * 1e-6,
             ratio[0], ratio[1], ratio[2],
             "%.0f ms" % (first * 1e3) if first is not None else "",
             "%.2e" % diff[0] if diff else "", "%.2e" % diff[1] if diff else ""))
    log("")
    for name, what, _, _, first, _, compiled, _ in rows:
        if first is not None:
            log("%s, %s, first call: %s" % (name, what, compiled))
    log("Dr.Jit's kernels: %s" % target)
    log("end: %s" % uptime())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
