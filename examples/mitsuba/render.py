#!/usr/bin/env python3
"""render.py [TSBRDF] [-o OUT.png] - every tsbrdf preset on a sphere in Mitsuba 3.

Bakes each preset (`tsbrdf materials`) with
    tsbrdf bake --material NAME -o NAME.bsdf
into a work directory, renders it as the `measured` material of a sphere
(scene.py: a point light up and to the left of the camera, a dim constant
environment) with Mitsuba 3's scalar_rgb variant, and puts the renders side
by side, each labelled with its preset's name, in one PNG (default
docs/presets-mitsuba.png under the repository).

TSBRDF is the program (default $TSBRDF, else build/tsbrdf of the
repository). Mitsuba comes from PyPI into the venv that the test
tests/io/rgl_mitsuba.py makes and reuses: venv/ in the build directory that
holds TSBRDF (so after `ctest -R rgl_mitsuba` nothing is downloaded). The
.bsdf files and the EXR of each render go to mitsuba-presets/ beside it.
Options: -o OUT.png, --size PIXELS (128), --spp N (128), --exposure EV
(-0.5: one for all presets, then x / (1 + x) and sRGB). About 45 s on two
cores.
"""
import os
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(os.path.dirname(here))
sys.path.insert(0, os.path.join(repo, "tests", "io"))
sys.path.insert(0, here)
import rgl_mitsuba  # noqa: E402  (ensure_venv: the test's venv)


def parse(argv):
    opts = {"tsbrdf": os.environ.get("TSBRDF", os.path.join(repo, "build", "tsbrdf")),
            "out": os.path.join(repo, "docs", "presets-mitsuba.png"),
            "size": 128, "spp": 128, "exposure": -0.5}
    it = iter(argv)
    for a in it:
        if a in ("-o", "--output"):
            opts["out"] = next(it)
        elif a == "--size":
            opts["size"] = int(next(it))
        elif a == "--spp":
            opts["spp"] = int(next(it))
        elif a == "--exposure":
            opts["exposure"] = float(next(it))
        elif a in ("-h", "--help"):
            print(__doc__)
            sys.exit(0)
        elif a.startswith("-"):
            sys.exit("render.py: unknown option %s" % a)
        else:
            opts["tsbrdf"] = a
    opts["tsbrdf"] = os.path.abspath(opts["tsbrdf"])
    opts["out"] = os.path.abspath(opts["out"])
    return opts


def presets(tsbrdf):
    out = subprocess.check_output([tsbrdf, "materials"], text=True)
    return [line.split()[0] for line in out.splitlines()
            if line and not line[0].isspace() and line != "..."]


# A 5 x 7 bitmap font for the labels: lower case, digits and '-'.
GLYPHS = {
    "a": "00000 00000 01110 00001 01111 10001 01111",
    "b": "10000 10000 10110 11001 10001 10001 11110",
    "c": "00000 00000 01110 10000 10000 10001 01110",
    "d": "00001 00001 01101 10011 10001 10001 01111",
    "e": "00000 00000 01110 10001 11111 10000 01110",
    "f": "00110 01001 01000 11100 01000 01000 01000",
    "g": "00000 00000 01111 10001 01111 00001 11110",
    "h": "10000 10000 10110 11001 10001 10001 10001",
    "i": "00100 00000 01100 00100 00100 00100 01110",
    "l": "01100 00100 00100 00100 00100 00100 01110",
    "m": "00000 00000 11010 10101 10101 10001 10001",
    "n": "00000 00000 10110 11001 10001 10001 10001",
    "o": "00000 00000 01110 10001 10001 10001 01110",
    "p": "00000 00000 11110 10001 11110 10000 10000",
    "r": "00000 00000 10110 11001 10000 10000 10000",
    "s": "00000 00000 01110 10000 01110 00001 11110",
    "u": "00000 00000 10001 10001 10001 10011 01101",
    "v": "00000 00000 10001 10001 10001 01010 00100",
    "8": "01110 10001 10001 01110 10001 10001 01110",
    "-": "00000 00000 00000 11111 00000 00000 00000",
}


def label(img, text, scale=2):
    """Writes text in white on a dark band at the bottom of img (H, W, 3),
    centred; an unknown character is a blank."""
    import numpy as np
    h, w = img.shape[:2]
    gh, gw = 7 * scale, 6 * scale
    band = gh + 2 * scale
    img[h - band:, :, :] *= 0.25
    x0 = max(0, (w - gw * len(text)) // 2)
    y0 = h - band + scale
    for k, ch in enumerate(text):
        rows = GLYPHS.get(ch)
        if rows is None:
            continue
        bits = np.array([[c == "1" for c in r] for r in rows.split()])
        big = np.kron(bits, np.ones((scale, scale), dtype=bool))
        x = x0 + k * gw
        if x + big.shape[1] > w:
            break
        img[y0:y0 + gh, x:x + big.shape[1]][big] = 1.0


def main():
    o = parse(sys.argv[1:])
    build = os.path.dirname(o["tsbrdf"])
    venv = os.path.join(build, "venv")
    if os.path.realpath(sys.prefix) != os.path.realpath(venv):
        py = rgl_mitsuba.ensure_venv(build)
        if py is None:
            return 1
        args = [o["tsbrdf"], "-o", o["out"], "--size", str(o["size"]),
                "--spp", str(o["spp"]), "--exposure", str(o["exposure"])]
        return subprocess.call([py, os.path.abspath(__file__)] + args)

    import numpy as np
    import mitsuba as mi
    import scene
    mi.set_variant("scalar_rgb")
    work = os.path.join(build, "mitsuba-presets")
    os.makedirs(work, exist_ok=True)
    tiles = []
    t0 = time.time()
    for name in presets(o["tsbrdf"]):
        path = os.path.join(work, name + ".bsdf")
        subprocess.check_call([o["tsbrdf"], "bake", "--material", name, "-o", path])
        t1 = time.time()
        img = mi.render(mi.load_dict(scene.scene(path, o["size"])), spp=o["spp"])
        mi.Bitmap(img).write(os.path.join(work, name + ".exr"))
        tiles.append((name, np.array(img)[:, :, :3]))
        print("%-10s %.1f s" % (name, time.time() - t1), flush=True)
    # One exposure for all, then x / (1 + x) on each channel (the specular
    # highlights of the sharp metals compress instead of clipping), sRGB.
    pad = 4
    size = o["size"]
    rows = np.ones((size, len(tiles) * (size + pad) - pad, 3), dtype=np.float32)
    for k, (name, rgb) in enumerate(tiles):
        x = rgb * 2.0 ** o["exposure"]
        tile = (x / (1.0 + x)).astype(np.float32)
        label(tile, name)
        rows[:, k * (size + pad):k * (size + pad) + size] = tile
    bmp = mi.Bitmap(rows, mi.Bitmap.PixelFormat.RGB)
    bmp = bmp.convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, srgb_gamma=True)
    os.makedirs(os.path.dirname(o["out"]), exist_ok=True)
    bmp.write(o["out"])
    print("wrote %s (%d presets, %.1f s)" % (o["out"], len(tiles), time.time() - t0))
    return 0


if __name__ == "__main__":
    sys.exit(main())
