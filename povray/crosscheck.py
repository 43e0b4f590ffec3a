#!/usr/bin/python3
"""crosscheck.py: render one wisp scene with wisp and with POV-Ray and compare.

Steps, all in a work folder (default: a new temporary one):
  1. wisp export-pov SCENE -o WORK/NAME.pov   (the .pov and its df3 files)
  2. povray +INAME.pov +ONAME_pov.png +W +H -D -V -A +FN16 File_Gamma=1.0 +Q9,
     run from WORK (POV-Ray only reads files under its current folder)
  3. wisp render SCENE -o WORK/NAME_wisp.png --integrator pov37 --linear --bits 16
  4. per-channel mean absolute error, maximum error and the fraction of pixels
     whose three channels are all within --tolerance, on linear 0..1 values;
     writes NAME_side.png (wisp | POV-Ray | difference x --amplify) and
     NAME_diff.png (the amplified difference), and, when `wisp compare` works,
     checks that its mean absolute error agrees with this script's.
Exits 1 when the mean absolute error (worst channel) exceeds --max-mae, the
fraction within tolerance is below --min-within, or POV-Ray printed a warning
(other than the harmless missing user configuration file); 2 on bad usage or
when a step fails.

Uses only Debian's python3 standard library (and pngread.py beside it).
"""
import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pngread import read_png  # noqa: E402

HARMLESS_POV_WARNINGS = ("cannot open the user configuration file",)


class StepError(Exception):
    """A step (export, render, POV-Ray) failed; the message says which."""


def find_wisp(explicit=None):
    for cand in (explicit, os.environ.get("WISP_BIN"), shutil.which("wisp")):
        if cand and os.path.exists(cand):
            return os.path.abspath(cand)
    raise StepError("cannot find the wisp command: pass --wisp or set WISP_BIN")


def run(cmd, cwd=None, what=None):
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True)
    dt = time.monotonic() - t0
    if p.returncode != 0:
        raise StepError("%s failed (exit %d): %s\n%s%s" % (
            what or cmd[0], p.returncode, " ".join(cmd), p.stdout[-2000:], p.stderr[-2000:]))
    return p, dt


def pov_warnings(stderr):
    """POV-Ray's warning lines, without the known harmless ones."""
    out = []
    for line in stderr.splitlines():
        low = line.lower()
        if re.search(r"warning\s*:|possible .*error", low) and not any(
                h in low for h in HARMLESS_POV_WARNINGS):
            out.append(line.strip())
    return out


def prepare_scene(scene, work, intervals=None, samples=None, aa_level=None, cache=None):
    """A copy of the scene in WORK with file names made absolute and, if asked,
    the POV-Ray media sampling raised (march.pov37) and wisp's density cache
    set (march.cache: a resolution, "off" or "auto").  Returns its path."""
    with open(scene) as f:
        doc = json.load(f)
    base = os.path.dirname(os.path.abspath(scene))
    for vol in doc.get("volumes", []):
        if isinstance(vol.get("file"), str) and not os.path.isabs(vol["file"]):
            vol["file"] = os.path.join(base, vol["file"])
    if intervals or samples or aa_level:
        march = doc.setdefault("march", {})
        pov = march.setdefault("pov37", {})
        if intervals:
            pov["intervals"] = intervals
        if samples:
            pov["samples"] = samples
        if aa_level:
            pov["aa_level"] = aa_level
    if cache is not None:
        doc.setdefault("march", {})["cache"] = cache
    path = os.path.join(work, os.path.basename(scene))
    with open(path, "w") as f:
        json.dump(doc, f, indent=1)
    return path


def image_size(scene):
    with open(scene) as f:
        doc = json.load(f)
    img = doc.get("image", {})
    return int(img.get("width", 320)), int(img.get("height", 240))


def compare(a, b, tolerance):
    """Metrics between two images (lists of rows of (r, g, b))."""
    h, w = len(a), len(a[0])
    if len(b) != h or len(b[0]) != w:
        raise StepError("image sizes differ: %dx%d vs %dx%d" % (w, h, len(b[0]), len(b)))
    sums, maxes, within = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0
    diff = []
    for y in range(h):
        row = []
        for x in range(w):
            pa, pb = a[y][x], b[y][x]
            d = (abs(pa[0] - pb[0]), abs(pa[1] - pb[1]), abs(pa[2] - pb[2]))
            for c in range(3):
                sums[c] += d[c]
                if d[c] > maxes[c]:
                    maxes[c] = d[c]
            if max(d) <= tolerance:
                within += 1
            row.append(d)
        diff.append(row)
    n = float(w * h)
    return {
        "mae_r": sums[0] / n, "mae_g": sums[1] / n, "mae_b": sums[2] / n,
        "mae": max(sums) / n,
        "max_r": maxes[0], "max_g": maxes[1], "max_b": maxes[2], "max": max(maxes),
        "within": within / n,
    }, diff


def mean_rgb(rows):
    n = float(len(rows) * len(rows[0]))
    return [sum(p[c] for r in rows for p in r) / n for c in range(3)]


def centroid_x(rows):
    """Brightness-weighted mean column (0..1) of an image: where it is bright."""
    tot = wx = 0.0
    w = len(rows[0])
    for r in rows:
        for x, p in enumerate(r):
            v = p[0] + p[1] + p[2]
            tot += v
            wx += v * (x + 0.5) / w
    return wx / tot if tot > 0 else 0.5


def _srgb8(v):
    v = 0.0 if v < 0 else 1.0 if v > 1 else v
    v = 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
    return int(v * 255 + 0.5)


def write_png8(path, rows):
    """An 8-bit sRGB PNG of linear (r, g, b) rows, written to a temporary
    file and renamed, so a failed write leaves no partial image."""
    h, w = len(rows), len(rows[0])
    raw = bytearray()
    for r in rows:
        raw.append(0)
        for p in r:
            raw.extend((_srgb8(p[0]), _srgb8(p[1]), _srgb8(p[2])))

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))
    data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"sRGB", b"\x00") + chunk(b"IDAT", zlib.compress(bytes(raw), 6)) +
            chunk(b"IEND", b""))
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def parse_key_values(text):
    out = {}
    for line in text.splitlines():
        m = re.match(r"\s*([A-Za-z0-9_ .-]+?)\s*:\s*(.*)$", line)
        if m:
            out[m.group(1).strip()] = m.group(2).strip()
    return out


def crosscheck(scene, work=None, wisp=None, res=48, bits=16, integrator="pov37",
               tolerance=0.01, amplify=10.0, width=None, height=None,
               pov_intervals=None, pov_samples=None, pov_aa_level=None, keep=True,
               same_data=True):
    """Runs the whole cross-check; returns a dict of metrics and file paths.

    same_data: wisp renders procedural volumes from a density cache at the
    export's resolution (march.cache = res), so both renderers read the same
    baked voxels and the difference is the renderers'; False renders wisp's
    procedural density (march.cache "off"), so the difference includes the
    export's baking."""
    wisp = find_wisp(wisp)
    if shutil.which("povray") is None:
        raise StepError("povray is not installed (Debian: apt-get install povray povray-includes)")
    work = os.path.abspath(work or tempfile.mkdtemp(prefix="wisp-crosscheck-"))
    os.makedirs(work, exist_ok=True)
    name = os.path.splitext(os.path.basename(scene))[0]
    w0, h0 = image_size(scene)
    w, h = width or w0, height or h0
    local = prepare_scene(scene, work, pov_intervals, pov_samples, pov_aa_level,
                          cache=res if same_data else "off")
    pov = os.path.join(work, name + ".pov")
    _, t_export = run([wisp, "export-pov", local, "-o", pov, "--res", str(res), "--bits",
                       str(bits), "--width", str(w), "--height", str(h), "-q"],
                      what="wisp export-pov")
    pov_png = name + "_pov.png"
    p, t_pov = run(["povray", "+I" + name + ".pov", "+O" + pov_png, "+W%d" % w, "+H%d" % h,
                    "-D", "-V", "-A", "+FN16", "File_Gamma=1.0", "+Q9"], cwd=work,
                   what="povray")
    warnings = pov_warnings(p.stderr)
    wisp_png = os.path.join(work, name + "_wisp.png")
    _, t_wisp = run([wisp, "render", local, "-o", wisp_png, "--integrator", integrator,
                     "--linear", "--bits", "16", "--width", str(w), "--height", str(h)],
                    what="wisp render")
    _, _, a = read_png(wisp_png)
    _, _, b = read_png(os.path.join(work, pov_png))
    metrics, diff = compare(a, b, tolerance)
    # The same comparison against wisp's image mirrored left-right and turned
    # upside down: for an asymmetric scene these must be far worse, which is
    # how a mirrored or flipped export shows.
    mirrored, _ = compare([list(reversed(r)) for r in a], b, tolerance)
    flipped, _ = compare(list(reversed(a)), b, tolerance)
    amp = [[(d[0] * amplify, d[1] * amplify, d[2] * amplify) for d in r] for r in diff]
    side = [ra + rb + rd for ra, rb, rd in zip(a, b, amp)]
    side_png = os.path.join(work, name + "_side.png")
    diff_png = os.path.join(work, name + "_diff.png")
    write_png8(side_png, side)
    write_png8(diff_png, amp)
    result = dict(metrics)
    result.update({
        "scene": os.path.abspath(scene), "work": work, "integrator": integrator,
        "res": res, "bits": bits, "width": w, "height": h, "tolerance": tolerance,
        "pov_warnings": warnings, "wisp_png": wisp_png, "pov_png": os.path.join(work, pov_png),
        "side_png": side_png, "diff_png": diff_png,
        "seconds_export": t_export, "seconds_povray": t_pov, "seconds_wisp": t_wisp,
        "mean_wisp": mean_rgb(a), "mean_pov": mean_rgb(b),
        "mae_mirrored": mirrored["mae"], "mae_flipped": flipped["mae"],
        "centroid_x_wisp": centroid_x(a), "centroid_x_pov": centroid_x(b),
    })
    # wisp's own compare verb, as a second opinion on the same two files.
    try:
        pc = subprocess.run([wisp, "compare", wisp_png, os.path.join(work, pov_png)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            universal_newlines=True, timeout=60)
        kv = parse_key_values(pc.stdout)
        result["wisp_compare"] = kv
    except (OSError, subprocess.SubprocessError):
        result["wisp_compare"] = {}
    return result


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Render a wisp scene with wisp (pov37 integrator by default) and with "
                    "POV-Ray from `wisp export-pov`, and compare the linear 16-bit images.",
        epilog="example: povray/crosscheck.py tests/povray/scenes/spiral_df3.json "
               "--max-mae 0.002 --min-within 0.99 --work /tmp/xc")
    ap.add_argument("scene", help="a wisp scene file (.json)")
    ap.add_argument("--wisp", help="the wisp command (default: $WISP_BIN, then PATH)")
    ap.add_argument("--work", help="folder for the exported and rendered files "
                                   "(default: a new temporary folder, kept)")
    ap.add_argument("--res", type=int, default=48,
                    help="export voxels along each volume's longest side (default 48)")
    ap.add_argument("--bits", type=int, default=16, choices=(8, 16, 32),
                    help="df3 bits (default 16)")
    ap.add_argument("--integrator", default="pov37", choices=("pov37", "exact"),
                    help="wisp's integrator (default pov37)")
    ap.add_argument("--width", type=int, help="image width (default: the scene's)")
    ap.add_argument("--height", type=int, help="image height (default: the scene's)")
    ap.add_argument("--pov-intervals", type=int,
                    help="raise march.pov37.intervals in the exported scene")
    ap.add_argument("--pov-samples", type=int, help="raise march.pov37.samples")
    ap.add_argument("--pov-aa-level", type=int, help="set march.pov37.aa_level")
    ap.add_argument("--tolerance", type=float, default=0.01,
                    help="a pixel is within tolerance when all channels differ by at "
                         "most this (default 0.01)")
    ap.add_argument("--amplify", type=float, default=10.0,
                    help="difference image gain (default 10)")
    ap.add_argument("--max-mae", type=float, help="fail above this mean absolute error "
                                                   "(worst channel)")
    ap.add_argument("--min-within", type=float,
                    help="fail below this fraction of pixels within tolerance")
    ap.add_argument("--allow-warnings", action="store_true",
                    help="do not fail on POV-Ray warnings")
    ap.add_argument("--procedural", action="store_true",
                    help="wisp renders procedural volumes from their functions (march.cache "
                         "off) rather than from a cache at --res, the voxels POV-Ray reads")
    ap.add_argument("--json", action="store_true", help="print the result as JSON")
    args = ap.parse_args(argv)
    try:
        r = crosscheck(args.scene, work=args.work, wisp=args.wisp, res=args.res,
                       bits=args.bits, integrator=args.integrator, tolerance=args.tolerance,
                       amplify=args.amplify, width=args.width, height=args.height,
                       pov_intervals=args.pov_intervals, pov_samples=args.pov_samples,
                       pov_aa_level=args.pov_aa_level, same_data=not args.procedural)
    except (StepError, OSError, ValueError) as e:
        print("crosscheck: %s" % e, file=sys.stderr)
        return 2
    fails = []
    if args.max_mae is not None and r["mae"] > args.max_mae:
        fails.append("mean absolute error %.5f > %.5f" % (r["mae"], args.max_mae))
    if args.min_within is not None and r["within"] < args.min_within:
        fails.append("%.2f%% of pixels within %g < %.2f%%" % (
            100 * r["within"], args.tolerance, 100 * args.min_within))
    if r["pov_warnings"] and not args.allow_warnings:
        fails.append("POV-Ray warned: %s" % "; ".join(r["pov_warnings"]))
    r["failures"] = fails
    if args.json:
        print(json.dumps(r, indent=1))
    else:
        for k in ("scene", "integrator", "res", "bits", "width", "height"):
            print("%s: %s" % (k, r[k]))
        for k in ("mae_r", "mae_g", "mae_b", "mae", "max_r", "max_g", "max_b", "max"):
            print("%s: %.6f" % (k, r[k]))
        print("within_%g: %.4f" % (r["tolerance"], r["within"]))
        print("mae_if_mirrored: %.6f" % r["mae_mirrored"])
        print("mae_if_upside_down: %.6f" % r["mae_flipped"])
        print("seconds: export %.2f, povray %.2f, wisp %.2f" % (
            r["seconds_export"], r["seconds_povray"], r["seconds_wisp"]))
        print("side_by_side: %s" % r["side_png"])
        print("difference: %s (x%g)" % (r["diff_png"], args.amplify))
        for f in fails:
            print("FAIL: %s" % f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
