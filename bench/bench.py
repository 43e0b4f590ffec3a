#!/usr/bin/python3
"""bench/bench.py: runs wisp's benchmarks against their peers and writes
bench/RESULTS.md.  Called by bench/run.sh after the build; see that file.

Rules kept here: every timing is the median of RUNS runs (>= 5);
every comparison is a ratio taken inside one run (the two commands run back
to back in each run, and the median of the per-run ratios is reported); peak
memory is /usr/bin/time -v's maximum resident set size (or the process's own
VmHWM for in-process benchmarks).  A section whose subject has not been
built prints "not available" and why, instead of a number.
"""
import argparse
import datetime
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIME = "/usr/bin/time"


# --------------------------------------------------------------------------
# running and timing
# --------------------------------------------------------------------------

class Failed(Exception):
    pass


def run(cmd, cwd=None, timeout=1800):
    """Runs cmd under /usr/bin/time -v; returns (wall seconds, peak RSS kB,
    stdout).  Raises Failed with the command's stderr on a non-zero exit."""
    tfile = os.path.join(WORK, ".time.txt")
    full = ([TIME, "-v", "-o", tfile] if os.path.exists(TIME) else []) + cmd
    t0 = time.perf_counter()
    p = subprocess.run(full, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=timeout, text=True)
    dt = time.perf_counter() - t0
    rss, cpu = None, None
    if os.path.exists(TIME) and os.path.exists(tfile):
        with open(tfile) as f:
            tv = f.read()
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", tv)
        rss = int(m.group(1)) if m else None
        u = re.search(r"User time \(seconds\): ([\d.]+)", tv)
        sy = re.search(r"System time \(seconds\): ([\d.]+)", tv)
        cpu = float(u.group(1)) + float(sy.group(1)) if u and sy else None
    LAST_CPU[0] = cpu
    if p.returncode != 0:
        msg = (p.stderr.strip().splitlines() or ["exit %d" % p.returncode])[-1]
        raise Failed("%s: %s" % (os.path.basename(cmd[0]) + " " + " ".join(cmd[1:2]), msg))
    return dt, rss, p.stdout


def timed(cmds, runs):
    """Runs each command of the dict cmds (an argv list, or (argv, cwd))
    once per run, round-robin, runs times.  Returns {name: {"t": [..], "rss": max kB}}."""
    out = {k: {"t": [], "cpu": [], "rss": 0} for k in cmds}
    for _ in range(runs):
        for k, c in cmds.items():
            dt, rss, _ = run(c[0], cwd=c[1]) if isinstance(c, tuple) else run(c)
            out[k]["t"].append(dt)
            out[k]["cpu"].append(LAST_CPU[0] if LAST_CPU[0] is not None else float("nan"))
            out[k]["rss"] = max(out[k]["rss"], rss or 0)
    return out


def med(v):
    return statistics.median(v)


def ratio(res, slow, fast, key="t"):
    """Median over runs of t(slow) / t(fast), each pair from one run (key
    "cpu": the same for user + system CPU seconds)."""
    return med([a / b for a, b in zip(res[slow][key], res[fast][key])])


def mb(kb):
    return "%.0f MB" % (kb / 1024.0) if kb else "-"


def met(value, target, higher=True):
    if value is None:
        return "-"
    ok = value >= target if higher else value <= target
    return "yes" if ok else "**no**"


# --------------------------------------------------------------------------
# images: wisp writes PFM (linear), POV-Ray a 16-bit PPM with File_Gamma 1
# --------------------------------------------------------------------------

def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    ch = 3 if kind == b"PF" else 1
    img = data[: w * h * ch].reshape(h, w, ch)
    return img[::-1].astype(np.float64)  # PFM rows run bottom to top


def read_ppm(path):
    with open(path, "rb") as f:
        raw = f.read()
    # header: P6 <ws> w <ws> h <ws> maxval <one ws>
    m = re.match(rb"P6\s+(?:#.*\s+)*(\d+)\s+(\d+)\s+(\d+)\s", raw)
    if not m:
        raise Failed("%s: not a binary PPM" % path)
    w, h, mx = int(m.group(1)), int(m.group(2)), int(m.group(3))
    dt = ">u2" if mx > 255 else "u1"
    img = np.frombuffer(raw[m.end():], dtype=dt)[: w * h * 3].reshape(h, w, 3)
    return img.astype(np.float64) / mx


def read_image(path):
    return read_pfm(path) if path.endswith(".pfm") else read_ppm(path)


def mad(a, b):
    """Mean absolute difference over all pixels and channels of two linear
    images, each clipped to [0, 1] (POV-Ray clips its output)."""
    a, b = read_image(a), read_image(b)
    if a.shape != b.shape:
        raise Failed("images differ in size: %s vs %s" % (a.shape, b.shape))
    return float(np.mean(np.abs(np.clip(a, 0, 1) - np.clip(b, 0, 1))))


# --------------------------------------------------------------------------
# scene helpers
# --------------------------------------------------------------------------

def load_scene(path):
    with open(path) as f:
        return json.load(f)


def absolutise(node, base):
    """Makes file names in a scene absolute so a copy can live elsewhere."""
    if isinstance(node, dict):
        return {k: absolutise(v, base) for k, v in node.items()}
    if isinstance(node, list):
        return [absolutise(v, base) for v in node]
    if isinstance(node, str) and not os.path.isabs(node) and "." in node:
        cand = os.path.join(base, node)
        if os.path.exists(cand):
            return os.path.abspath(cand)
    return node


def write_scene(scene, name):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    return path


def variant(scene_path, name, march=None, image=None):
    s = absolutise(load_scene(scene_path), os.path.dirname(os.path.abspath(scene_path)))
    if march:
        s.setdefault("march", {}).update(march)
    if image:
        s.setdefault("image", {}).update(image)
    return write_scene(s, name)


# --------------------------------------------------------------------------
# sections
# --------------------------------------------------------------------------

def machine():
    cpu = platform.processor() or "?"
    try:
        with open("/proc/cpuinfo") as f:
            m = re.search(r"model name\s*:\s*(.*)", f.read())
            cpu = m.group(1).strip() if m else cpu
    except OSError:
        pass
    cc = subprocess.run(["gcc", "--version"], stdout=subprocess.PIPE, text=True).stdout
    pov = subprocess.run(["povray", "--version"], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True).stdout if shutil.which("povray") else ""
    pm = re.search(r"POV-Ray (\S+)", pov)
    flags = ""
    try:
        with open("/proc/cpuinfo") as f:
            fl = re.search(r"flags\s*:\s*(.*)", f.read()).group(1).split()
            flags = " ".join(x for x in ("sse4_2", "avx", "avx2", "fma", "avx512f") if x in fl)
    except (OSError, AttributeError):
        pass
    return {
        "cpu": cpu, "cores": os.cpu_count(), "flags": flags,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "cc": cc.splitlines()[0] if cc else "?",
        "povray": pm.group(1) if pm else "not installed",
        "kernel": platform.release(),
    }


def sec_noise(args, out):
    out.append("## Noise: points per second, one thread\n")
    res = {}
    for layout in ("random", "ray"):
        for v, b in args.variants:
            exe = os.path.join(b, "bench_noise")
            if not os.path.exists(exe):
                continue
            try:
                _, rss, so = run([exe, str(max(args.runs, 7) if not args.quick else 3), "65536",
                                  layout])
            except Failed as e:
                out.append("not available (%s)\n" % e)
                return
            key = "%s, %s" % (layout, v)
            res[key] = json.loads(so)
            res[key]["rss"] = rss
    if not res:
        out.append("not available (bench_noise did not build)\n")
        return
    vs = list(res)
    first = res[vs[0]]
    out.append("%d points, the same for every library, in two layouts: *random* (uniform in "
               "[-64, 64)^3) and *ray* (%d samples 0.05 apart along each of %d random rays, as a "
               "ray marcher asks).  Batch = `wisp_noise_eval_batch` on chunks of %d points; grid = "
               "`wisp_noise_eval_grid` on a 64x32x32 box at step 0.05 (its own points, the same in "
               "both layouts).  "
               "6 octaves, lacunarity 2, gain 0.5.  Thread CPU time, median of %d runs.  libnoise "
               "uses QUALITY_BEST (quintic fade, as improved Perlin); its turbulence analogue is "
               "Billow (a sum of |noise|).\n"
               % (first["points"], first["chunk"], first["points"] // first["chunk"],
                  first["chunk"], first["runs"]))
    out.append("| kernel | implementation | " + " | ".join("M pts/s (%s)" % v for v in vs) + " |")
    out.append("|---|---|" + "---:|" * len(vs))
    for i, k in enumerate(first["kernels"]):
        cells = ["%.1f" % res[v]["kernels"][i]["mpts"] for v in vs]
        out.append("| %s | %s | %s |" % (k["name"], k["impl"], " | ".join(cells)))
    out.append("")
    out.append("| wisp speed-up (same run) | " + " | ".join(vs) + " | target | met |")
    out.append("|---|" + "---:|" * len(vs) + "---:|---|")
    for i, r in enumerate(first["ratios"]):
        cells = ["%.2fx" % res[v]["ratios"][i]["speedup"] for v in vs]
        tgt = r["target"]
        worst = min(res[v]["ratios"][i]["speedup"] for v in vs)
        best = max(res[v]["ratios"][i]["speedup"] for v in vs)
        verdict = "-"
        if tgt:
            verdict = "yes" if worst >= tgt else ("in some columns" if best >= tgt else "**no**")
        out.append("| %s | %s | %s | %s |" % (r["name"], " | ".join(cells),
                                            ("%.1fx" % tgt) if tgt else "-", verdict))
    out.append("\nPeak memory (each run): %s\n" % mb(max(res[v]["rss"] or 0 for v in vs)))
    SUMMARY["noise"] = {v: {r["name"]: r["speedup"] for r in res[v]["ratios"]} for v in vs}


def sec_bake(args, out):
    out.append("## Bake: %d^3 cloud, 1 and 2 threads; df3 write\n" % args.bake_res)
    n3 = float(args.bake_res) ** 3
    scene = args.scene if os.path.exists(args.scene) else "-"
    # Thread scaling through the command, as a user runs it: parse, bake and
    # the df3 write; the write is timed on its own below (a small part).
    why = wisp_ok(args, "bake")
    if not why and scene == "-":
        why = "examples/default.json does not exist yet"
    if why:
        out.append("`wisp bake --threads N`: not available (%s)\n" % why)
    else:
        cmds = {t: [args.wisp, "bake", scene, "--res", str(args.bake_res), "-o",
                    os.path.join(WORK, "cli_bake.df3"), "--threads", str(t)] for t in (1, 2)}
        try:
            r = timed(cmds, args.runs)
            sp, spc = ratio(r, 1, 2), ratio(r, 1, 2, "cpu")
            out.append("`wisp bake %s --res %d -o grid.df3 --threads N` (the whole command), "
                       "the two thread counts back to back in each run:\n"
                       % (os.path.relpath(scene, ROOT), args.bake_res))
            out.append("| threads | wall (median) | voxels/s (wall) | CPU (median) | voxels per CPU-second | 1T / 2T wall (target 1.8x) | peak RSS |")
            out.append("|---|---:|---:|---:|---:|---:|---:|")
            for t in (1, 2):
                out.append("| %d | %.2f s | %.2f M | %.2f s | %.2f M | %s | %s |" % (
                    t, med(r[t]["t"]), n3 / med(r[t]["t"]) / 1e6, med(r[t]["cpu"]),
                    n3 / med(r[t]["cpu"]) / 1e6,
                    "1" if t == 1 else "**%.2fx**%s (CPU ratio %.2fx)" % (
                        sp, "" if sp >= 1.8 else " (missed)", spc), mb(r[t]["rss"])))
            out.append("")
            SUMMARY["bake_threads"] = sp
        except Failed as e:
            out.append("`wisp bake --threads N`: not available (%s)\n" % e)
    # df3 write bandwidth of an in-memory grid, through the library.
    v, b = args.variants[0]
    exe = os.path.join(b, "bench_bake")
    if not os.path.exists(exe):
        out.append("df3 write: not available (bench_bake did not build: wisp_bake or the df3 "
                   "writer missing)\n")
        return
    try:
        _, rss, so = run([exe, scene, str(args.bake_res), str(args.runs),
                          os.path.join(WORK, "bake_write.df3"), "0"])
        r = json.loads(so)
    except (Failed, ValueError) as e:
        out.append("df3 write: not available (%s)\n" % e)
        return
    out.append("df3 write: `wisp_grid_write_df3` of the baked %d^3 grid (%s), 16 bit, %.1f MB "
               "written to a temporary file, synced and renamed (atomic_file.c): **%.0f MB/s** "
               "(median of %d, %.3f s; target 200 MB/s%s).  In-process `wisp_bake` of that grid "
               "with 2 threads: %.2f s wall, %.2f s CPU (%.2f M voxels per CPU-second).  Peak RSS "
               "of that process: %s.\n" % (
                   r["res"], r["source"] if r["source"] == "-" else os.path.relpath(r["source"], ROOT),
                   r["df3_bytes"] / 1e6, r["df3_mb_s"], r["runs"], r["df3_write_s"],
                   "" if r["df3_mb_s"] >= 200 else ", missed", r["t2_s"], r["cpu2_s"],
                   r["voxels"] / r["cpu2_s"] / 1e6 if r["cpu2_s"] else 0.0, mb(rss)))
    SUMMARY["df3_mb_s"] = r["df3_mb_s"]


def wisp_ok(args, verb):
    if not args.wisp or not os.path.exists(args.wisp):
        return "the wisp command did not build"
    p = subprocess.run([args.wisp, verb, "--help"], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        return "`wisp %s`: %s" % (verb, (p.stderr.strip().splitlines() or ["fails"])[-1])
    return None


def pov_cmd(pov, out_ppm, w, h):
    """POV-Ray on an exported scene, run from its folder (POV-Ray opens only
    files under the current folder): linear 16-bit PPM, no anti-aliasing
    (wisp's spp 1: one ray through each pixel centre), 2 threads."""
    return (["povray", "+I" + os.path.basename(pov), "+O" + out_ppm, "+W%d" % w, "+H%d" % h, "+WT2", "-D", "-V",
            "-GA", "+FP16", "File_Gamma=1.0", "-A", "Display=off", "Pause_When_Done=off",
            "Verbose=off"], os.path.dirname(pov))


def ttable(out, r, rows, base, target, extra_head):
    """A timing table: rows = [(key, label, extra cell)], ratios against the
    row base (its time / this row's time, per run, median), for wall time
    and for CPU time (user + system), the target applying to wall time."""
    bl = dict((k, l) for k, l, _ in rows)[base]
    tgt = "target %gx" % target if target else "no target"
    out.append("| run | wall (median) | %s / this, wall (%s) | CPU (median) | %s / this, CPU | %s | peak RSS |"
               % (bl, tgt, bl, extra_head))
    out.append("|---|---:|---:|---:|---:|---:|---:|")
    for k, label, extra in rows:
        if k == base:
            rw = rc = "1"
        else:
            w, c = ratio(r, base, k), ratio(r, base, k, "cpu")
            rw = "**%.2fx**%s" % (w, "" if not target or w >= target else " (missed)")
            rc = "%.2fx" % c
        out.append("| %s | %.3f s | %s | %.2f s | %s | %s | %s |" % (
            label, med(r[k]["t"]), rw, med(r[k]["cpu"]), rc, extra, mb(r[k]["rss"])))
    out.append("")


def sec_render(args, out):
    w, h = args.width, args.height
    out.append("## Render: examples/default.json at %dx%d, 2 threads\n" % (w, h))
    why = wisp_ok(args, "render") or wisp_ok(args, "export-pov")
    if not os.path.exists(args.scene):
        why = "examples/default.json does not exist yet"
    if not shutil.which("povray"):
        why = "povray is not installed"
    if why:
        out.append("not available (%s)\n" % why)
        return
    wisp = args.wisp
    # The export writes only the sky colour of a Gardner sky (pov_export.c, a
    # documented limitation), so both sides render the scene with that colour
    # as a plain background: the same picture, and the time ratio is speed.
    s = absolutise(load_scene(args.scene), os.path.dirname(args.scene))
    bg = s.get("background")
    plain = ""
    if isinstance(bg, dict) and isinstance(bg.get("sky"), dict) and "sky" in bg["sky"]:
        s["background"] = bg["sky"]["sky"]
        plain = (" with its Gardner sky replaced by the sky colour %s (what `wisp export-pov` "
                 "writes for it)" % json.dumps(bg["sky"]["sky"]))
    scene = write_scene(s, "default_plain.json")
    pov = os.path.join(WORK, "pov", "default.pov")
    os.makedirs(os.path.dirname(pov), exist_ok=True)
    try:
        run([wisp, "export-pov", scene, "-o", pov])
    except Failed as e:
        out.append("not available (%s)\n" % e)
        return
    f = {k: os.path.join(WORK, "render_%s.%s" % (k, "ppm" if k == "pov" else "pfm"))
         for k in ("pov", "pov37", "exact", "ref")}
    base = [wisp, "render", scene, "--width", str(w), "--height", str(h), "--threads", "2",
            "--quiet"]
    cmds = {
        "pov37": base + ["--integrator", "pov37", "-o", f["pov37"]],
        "exact": base + ["--integrator", "exact", "-o", f["exact"]],
        "pov": pov_cmd(pov, f["pov"], w, h),
    }
    # The same two with wisp's shadow table instead of the scene's shadow
    # rays: not POV-Ray's algorithm, so the MAD column says how far that
    # moves the picture.
    scene_t = variant(scene, "default_plain_table.json", march={"shadows": "table"})
    base_t = [wisp, "render", scene_t] + base[3:]
    for k in ("pov37", "exact"):
        f[k + "_t"] = os.path.join(WORK, "render_%s_table.pfm" % k)
        cmds[k + "_t"] = base_t + ["--integrator", k, "-o", f[k + "_t"]]
    try:
        r = timed(cmds, args.runs)
    except Failed as e:
        out.append("not available (%s)\n" % e)
        return
    # Converged reference: exact with a quarter of the step (view and shadow)
    # and 16 samples per pixel.
    m = s.get("march", {})
    step, sstep = m.get("step"), m.get("shadow_step")
    if not isinstance(step, (int, float)) and s.get("volumes"):
        # "auto": march.c's rule, 1/128 of the first volume's bounds diagonal
        b = s["volumes"][0].get("bounds", {})
        if "min" in b and "max" in b:
            step = float(np.linalg.norm(np.subtract(b["max"], b["min"]))) / 128.0
    if not isinstance(sstep, (int, float)) and isinstance(step, (int, float)):
        sstep = 2.0 * step  # march.c: auto shadow step = 2 view steps
    refm = {}
    note = ""
    if isinstance(step, (int, float)):
        refm["step"] = step / args.ref_div
        note = "step %g -> %g" % (step, step / args.ref_div)
    if isinstance(sstep, (int, float)):
        refm["shadow_step"] = sstep / args.ref_div
        note += ", shadow_step %g -> %g" % (sstep, sstep / args.ref_div)
    if not refm:
        note = "the scene sets no march.step: the reference differs only by spp"
    # the reference reads the model at every sample (no density cache)
    ref_scene = variant(scene, "default_reference.json", march=dict(refm, jitter=True, cache="off"))
    ref_cmd = [wisp, "render", ref_scene, "--width", str(w), "--height", str(h),
               "--threads", "2", "--quiet", "--integrator", "exact",
               "--spp", str(args.ref_spp), "-o", f["ref"]]
    # The reference is not timed and costs many renders: it is kept and
    # reused while the scene, the settings and the wisp binary are unchanged.
    import hashlib
    hsh = hashlib.sha256()
    for part in (ref_scene, wisp):
        with open(part, "rb") as fh:
            hsh.update(fh.read())
    hsh.update(repr(ref_cmd[3:]).encode())
    key = os.path.join(WORK, "render_ref.key")
    try:
        with open(key) as fh:
            cached = fh.read().split()
    except OSError:
        cached = []
    try:
        if len(cached) == 2 and cached[0] == hsh.hexdigest() and os.path.exists(f["ref"]):
            tref = float(cached[1])
        else:
            tref, _, _ = run(ref_cmd)
            with open(key, "w") as fh:
                fh.write("%s %.2f\n" % (hsh.hexdigest(), tref))
        e_exact, e_pov, e_pov37 = mad(f["exact"], f["ref"]), mad(f["pov"], f["ref"]), mad(f["pov37"], f["ref"])
        e_exact_t = mad(f["exact_t"], f["ref"])
        ref_ok = True
    except Failed as e:
        ref_ok = False
        out.append("reference render failed: %s\n" % e)
    d37 = mad(f["pov37"], f["pov"])
    d37t = mad(f["pov37_t"], f["pov"])
    r37, rex = ratio(r, "pov", "pov37"), ratio(r, "pov", "exact")
    out.append("Scene: examples/default.json%s.  " % plain)
    out.append("POV-Ray 3.7 renders the files of `wisp export-pov` (`+WT2 -A +FP16 File_Gamma=1.0`, "
               "the df3 parse included); wisp renders the scene from its own files, baking its "
               "density cache at the start of each render (included in its time).  Mean absolute "
               "difference (MAD) over linear RGB in [0, 1].\n")
    rows = [("pov", "POV-Ray 3.7", "-"),
            ("pov37", "wisp `--integrator pov37`", "%.5f vs POV-Ray (target 0.002%s)" % (
                d37, "" if d37 <= 0.002 else ", missed")),
            ("pov37_t", "wisp `--integrator pov37`, shadow table", "%.5f vs POV-Ray (target 0.002%s)" % (
                d37t, "" if d37t <= 0.002 else ", missed"))]
    if ref_ok:
        rows.append(("exact", "wisp `exact` (defaults)", "%.5f vs reference; POV-Ray %.5f%s" % (
            e_exact, e_pov, "" if e_exact <= e_pov else " (missed: above POV-Ray's)")))
        rows.append(("exact_t", "wisp `exact`, shadow table", "%.5f vs reference; POV-Ray %.5f%s" % (
            e_exact_t, e_pov, "" if e_exact_t <= e_pov else " (missed: above POV-Ray's)")))
    else:
        rows.append(("exact", "wisp `exact` (defaults)", "(no reference)"))
        rows.append(("exact_t", "wisp `exact`, shadow table", "(no reference)"))
    ttable(out, r, rows, "pov", 20, "MAD")
    if ref_ok:
        out.append("Reference: wisp exact, %d spp, %s (%.1f s).  MAD against it: wisp exact %.5f, "
                   "POV-Ray %.5f, wisp pov37 %.5f.\n" % (args.ref_spp, note, tref, e_exact, e_pov, e_pov37))
    SUMMARY["render"] = {"pov37_speedup": r37, "pov37_mad": d37, "exact_speedup": rex,
                         "pov37_table_speedup": ratio(r, "pov", "pov37_t"), "pov37_table_mad": d37t,
                         "exact_table_speedup": ratio(r, "pov", "exact_t")}


def march_variants(args, out, title, key, values):
    """The set-up of a section comparing examples/default.json with one
    march setting changed: its heading, then {value: output file} and
    {value: render command} at the benchmark's size on 2 threads, or None
    (with the reason written) when wisp or the scene is not there."""
    out.append("## %s: examples/default.json\n" % title)
    why = wisp_ok(args, "render")
    if not why and not os.path.exists(args.scene):
        why = "examples/default.json does not exist yet"
    if why:
        out.append("not available (%s)\n" % why)
        return None
    sc = {v: variant(args.scene, "default_%s_%s.json" % (key, v), march={key: v}) for v in values}
    f = {v: os.path.join(WORK, "%s_%s.pfm" % (key, v)) for v in sc}
    cmds = {v: [args.wisp, "render", sc[v], "--width", str(args.width), "--height",
                str(args.height), "--threads", "2", "--quiet", "-o", f[v]] for v in sc}
    return f, cmds


def sec_shadow(args, out):
    got = march_variants(args, out, "Shadow table vs shadow rays", "shadows", ("table", "rays"))
    if not got:
        return
    f, cmds = got
    w, h = args.width, args.height
    try:
        run(cmds["table"])
    except Failed as e:
        out.append('not available (march.shadows "table" is not accepted yet: %s)\n' % e)
        return
    run(cmds["rays"])
    if np.array_equal(read_image(f["table"]), read_image(f["rays"])):
        out.append('not available (march.shadows "table" is accepted but renders the same bits '
                   'as "rays": no shadow table is built yet)\n')
        return
    r = timed(cmds, args.runs)
    sp = ratio(r, "rays", "table")
    d = mad(f["table"], f["rays"])
    out.append("%dx%d, 2 threads, the scene's own integrator and steps, only march.shadows changed.\n" % (w, h))
    ttable(out, r, [("rays", "shadow rays", "-"),
                    ("table", "shadow table", "%.5f vs rays (target 0.005%s)" % (
                        d, "" if d <= 0.005 else ", missed"))], "rays", 8, "MAD")
    SUMMARY["shadow"] = {"speedup": sp, "mad": d}


def sec_cache(args, out):
    got = march_variants(args, out, "Density cache vs the model at every sample", "cache",
                         ("auto", "off"))
    if not got:
        return
    f, cmds = got
    w, h = args.width, args.height
    try:
        r = timed(cmds, args.runs)
    except Failed as e:
        out.append('not available (march.cache is not accepted: %s)\n' % e)
        return
    sp = ratio(r, "off", "auto")
    d = mad(f["auto"], f["off"])
    out.append("%dx%d, 2 threads, the scene's own integrator, shadows and steps; only march.cache "
               "changed (auto: a voxel per view step).  No target in the issue: the cache is how "
               "the render targets above are reached.\n" % (w, h))
    ttable(out, r, [("off", "model at every sample", "-"),
                    ("auto", "density cache", "%.5f vs the model" % d)], "off", None, "MAD")
    SUMMARY["cache"] = {"speedup": sp, "mad": d}


def sec_light(args, out):
    """Multiple scattering in exact (the light grid) against single
    scattering and the path integrator, on default.json's cumulus lit by
    its sun and by the sky (ambient 0, sky_light)."""
    out.append("## Light: multiple scattering on examples/default.json\n")
    why = wisp_ok(args, "render")
    if why:
        out.append("not available (%s)\n" % why)
        return
    w, h = args.width, args.height
    sky = {"ambient": [0, 0, 0], "sky_light": True}
    def scene(name, march):
        sc = absolutise(load_scene(args.scene), os.path.dirname(os.path.abspath(args.scene)))
        sc.update(sky)
        sc["march"] = march
        return write_scene(sc, name)
    sc = {"single": scene("light_single.json", {"integrator": "exact"}),
          "grid": scene("light_grid.json", {"integrator": "exact", "multiple_scattering": True}),
          "path": scene("light_path.json", {"integrator": "path", "max_bounces": 64})}
    f = {k: os.path.join(WORK, "light_%s.pfm" % k) for k in sc}
    path_spp = 4 if args.quick else 16
    cmds = {k: [args.wisp, "render", sc[k], "--width", str(w), "--height", str(h), "--threads", "2",
                "--quiet", "-o", f[k]] + (["--spp", str(path_spp)] if k == "path" else [])
            for k in sc}
    r = timed(cmds, args.runs)
    ref = os.path.join(WORK, "light_ref.pfm")
    ref_spp = 16 if args.quick else 128
    run([args.wisp, "render", sc["path"], "--width", str(w), "--height", str(h), "--threads", "2",
         "--quiet", "--spp", str(ref_spp), "--seed", "7", "-o", ref])
    def err(k):
        a, b = read_image(f[k]), read_image(ref)
        return float(np.mean(np.abs(a - b)))
    cost = ratio(r, "grid", "single", "cpu")
    out.append("%dx%d, 2 threads; errors are MAE (linear, unclipped) against the path integrator at "
               "%d spp (seed 7), which is itself noisy: the %d-spp path row's error is mostly "
               "the two renders' noise.\n" % (w, h, ref_spp, path_spp))
    ttable(out, r, [("single", "exact, single scattering", "%.4f vs path %d spp" % (err("single"), ref_spp)),
                    ("grid", "exact + multiple-scattering grid",
                     "%.4f vs path; CPU %.2fx single (target <= 3x: %s)" % (
                         err("grid"), cost, met(cost, 3, higher=False))),
                    ("path", "path, %d spp" % path_spp, "%.4f vs path %d spp" % (err("path"), ref_spp))],
           "single", None, "error")
    SUMMARY["light"] = {"cost": cost, "grid_mae": err("grid"), "single_mae": err("single")}
    light_cycles(args, out)


# The Cycles tier's scenes the benchmark times (tests/cycles/scenes), with the
# samples per pixel of Cycles' timed renders and the volume step rate the
# tier's references use (make_references.py).
CYCLES_BENCH = [("sun_t3_a90", 64, 1.0), ("sun_t15_a99", 64, 1.0), ("cumulus_back", 32, 0.25)]
# samples per pixel tried, steps of about 2^(1/4): the first that reaches
# Cycles' error is at most 1.19x the samples that would just do
PATH_LADDER = [4, 5, 6, 7, 8, 10, 11, 13, 16, 19, 23, 27, 32, 38, 45, 54, 64, 76, 91, 108, 128, 152, 181,
               215, 256, 304, 362, 431, 512, 609, 724, 861, 1024]
# seeds whose mean error must reach Cycles' (one seed's error moves by a
# few per cent: with a fine ladder it could stop on a lucky seed)
PATH_SEEDS = (1, 2)
# samples per pixel of the approximation's exact integrator: the tier's 16,
# then 4, 2 and 1 (the grid, not the pixel's samples, sets its error; at
# few samples the grid's fixed cost weighs against single scattering)
APPROX_SPP = (16, 4, 2, 1)


def light_cycles(args, out):
    """wisp against Blender Cycles (Debian's 3.4, CPU, 2 threads, 64 volume
    bounces) on the Cycles tier's scenes, errors against the tier's
    converged Cycles references (the mean of two seeds):
    - path: Cycles renders `runs` seeds at a fixed spp (one Blender session;
      Cycles' own render time, Blender's start left out); its median MAE is
      the error to reach; wisp path renders the smallest spp of PATH_LADDER
      whose mean MAE over PATH_SEEDS is at most that, then `runs` times
      (seed 1) for its wall time (the whole process: start, parse,
      majorants);
    - the approximation (exact + multiple_scattering, the tier's settings):
      its MAE and wall time, against Cycles' time for the converged
      reference's spp in this run (Cycles rendered again at 4 times the
      spp, its time fitted as a + b spp), against the manifest's time for
      the reference (when it was made, under another load) and against
      Cycles' time to the approximation's MAE (from the timed renders,
      MAE falling as 1/sqrt(spp))."""
    out.append("## Light: wisp against Cycles (the Cycles tier's scenes)\n")
    blender = shutil.which(os.environ.get("WISP_BLENDER", "blender"))
    if not blender:
        out.append("not available (blender is not installed)\n")
        return
    sys.path.insert(0, os.path.join(ROOT, "tests", "cycles"))
    import cyclestest as ct
    man = {(r["scene"], r["bounces"]): r for r in ct.manifest()["references"] if not r.get("renderer")}
    runs = 3 if args.quick else args.runs
    rows = []
    for name, cspp, rate in CYCLES_BENCH:
        scene = ct.load_scene(name)
        refs = [ct.reference(name, sd, 64) for sd in (1, 2)]
        ref = (refs[0] + refs[1]) / 2
        ref_noise = float(np.abs(refs[0] - refs[1]).mean())
        sp = write_scene(scene, "cyc_%s.json" % name)
        npy = os.path.join(WORK, "cyc_%s.seed{seed}.npy" % name)
        seeds = [str(10 + k) for k in range(runs)]
        cmd = [blender, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "--python",
               ct.CYCLES_RENDER, "--", sp, npy, "--spp", str(cspp), "--seed"] + seeds + [
                   "--bounces", "64", "--threads", "2", "--volume-step-rate", str(rate)]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=ct.blender_env())
        secs = [float(x) for x in re.findall(r"render ([0-9.]+) s\)", p.stdout)]
        cpus = [float(x) for x in re.findall(r"cpu ([0-9.]+) s, render", p.stdout)]
        if p.returncode != 0 or len(secs) != runs:
            raise Failed("blender on %s: exit %d: %s" % (name, p.returncode, p.stdout[-300:]))
        c_mae = med([float(np.abs(np.load(npy.replace("{seed}", sd)).astype(np.float64) - ref).mean())
                     for sd in seeds])
        c_t = med(secs)
        c_cpu = med(cpus) if len(cpus) == runs else None
        # Cycles' time for the converged reference's spp, in this run: its
        # render time is a + b spp, fitted through the timed spp and 4 times
        # it (the same seeds), and read at the reference's spp
        cmd4 = cmd[:cmd.index("--spp") + 1] + [str(4 * cspp)] + cmd[cmd.index("--spp") + 2:]
        cmd4[cmd4.index(npy)] = npy.replace(".seed", ".x4.seed")
        p4 = subprocess.run(cmd4, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=ct.blender_env())
        secs4 = [float(x) for x in re.findall(r"render ([0-9.]+) s\)", p4.stdout)]
        if p4.returncode != 0 or len(secs4) != runs:
            raise Failed("blender on %s at %d spp: exit %d: %s" % (name, 4 * cspp, p4.returncode, p4.stdout[-300:]))
        c_t4 = med(secs4)
        c_slope = (c_t4 - c_t) / (3 * cspp)
        c_fixed = c_t - c_slope * cspp
        # wisp path: the smallest ladder spp that reaches Cycles' error
        pps = {}
        for sd in PATH_SEEDS:
            ps = json.loads(json.dumps(scene))
            ps["march"] = {"integrator": "path", "max_bounces": 65, "seed": sd}
            pps[sd] = write_scene(ps, "cycpath_%s%s.json" % (name, "" if sd == 1 else "_seed%d" % sd))
        pp = pps[PATH_SEEDS[0]]
        pf = os.path.join(WORK, "cycpath_%s.pfm" % name)
        w_spp, w_mae = None, None
        for n in PATH_LADDER:
            es = []
            for sd in PATH_SEEDS:
                run([args.wisp, "render", pps[sd], "--threads", "2", "--quiet", "--spp", str(n), "-o", pf])
                es.append(float(np.abs(read_pfm(pf) - ref).mean()))
            e = float(np.mean(es))
            if e <= c_mae:
                w_spp, w_mae = n, e
                break
        w_t = w_cpu = None
        if w_spp:
            tp = timed({"p": [args.wisp, "render", pp, "--threads", "2", "--quiet", "--spp", str(w_spp),
                              "-o", pf]}, runs)
            w_t = med(tp["p"]["t"])
            w_cpu = med(tp["p"]["cpu"])
        # the approximation, the tier's settings (test_cycles.py run_approx),
        # at the tier's 16 samples per pixel and at 4
        a_s = json.loads(json.dumps(scene))
        a_s["march"] = dict(a_s.get("march", {}), integrator="exact", multiple_scattering=True)
        ap = write_scene(a_s, "cycapprox_%s.json" % name)
        af = {n: os.path.join(WORK, "cycapprox_%s_%d.pfm" % (name, n)) for n in APPROX_SPP}
        # single scattering at the same settings: the approximation's cost
        # against it (target <= 3x)
        s_s = json.loads(json.dumps(scene))
        s_s["march"] = dict(s_s.get("march", {}), integrator="exact")
        sgp = write_scene(s_s, "cycsingle_%s.json" % name)
        sf = os.path.join(WORK, "cycsingle_%s.pfm" % name)
        jobs = {n: [args.wisp, "render", ap, "--threads", "2", "--quiet", "--spp", str(n), "-o", af[n]]
                for n in APPROX_SPP}
        jobs.update({("single", n): [args.wisp, "render", sgp, "--threads", "2", "--quiet", "--spp", str(n),
                                     "-o", sf] for n in APPROX_SPP})
        ta = timed(jobs, runs)
        a_t = {n: med(ta[n]["t"]) for n in APPROX_SPP}
        a_cost = {n: a_t[n] / med(ta[("single", n)]["t"]) for n in APPROX_SPP}
        a_mae = {n: float(np.abs(read_pfm(af[n]) - ref).mean()) for n in APPROX_SPP}
        ref_t = sum(man[(name, 64)]["seconds"]) / 2 if (name, 64) in man else None
        ref_spp = man[(name, 64)]["spp"] if (name, 64) in man else None
        ref_now = c_fixed + c_slope * ref_spp if ref_spp else None
        # Cycles' time to the approximation's error: MAE ~ 1/sqrt(spp)
        c_to_a = {n: c_t * (c_mae / a_mae[n]) ** 2 if a_mae[n] > 0 else None for n in APPROX_SPP}
        rows.append((name, cspp, c_t, c_mae, w_spp, w_mae, w_t, a_t, a_mae, ref_t, ref_spp, c_to_a, ref_noise,
                     c_cpu, w_cpu, c_t4, ref_now, a_cost))
    out.append("80x60 pixels, 2 threads each, 64 volume bounces (wisp `max_bounces` 65).  Errors are MAE "
               "against the tier's converged Cycles reference (mean of its two seeds; its own two-seed "
               "noise in the table).  Cycles' times are its render call (Blender's start, about 2 s, left "
               "out); wisp's are the whole `wisp render` process.  Medians of %d runs (Cycles: %d seeds "
               "in one session).\n" % (runs, runs))
    out.append("| scene | ref. noise | Cycles: spp, time, MAE | wisp path: spp to that MAE (mean of 2 seeds), time, MAE | "
               "Cycles / path (target 5x) | the same, CPU time | approx. (exact spp): time, MAE | converged Cycles "
               "(this run, fitted) / approx. (target 50x) | converged Cycles (manifest) / approx. | "
               "Cycles to the approx.'s MAE / approx. | approx. / single scattering, wall (target <= 3x) |")
    out.append("|---|---:|---|---|---:|---|---|---:|---:|---:|---:|")
    summ = []
    for (name, cspp, c_t, c_mae, w_spp, w_mae, w_t, a_t, a_mae, ref_t, ref_spp, c_to_a, ref_noise,
         c_cpu, w_cpu, c_t4, ref_now, a_cost) in rows:
        sp_ratio = c_t / w_t if w_t else None
        cpu_ratio = c_cpu / w_cpu if c_cpu and w_cpu else None
        conv = {n: ref_now / a_t[n] if ref_now else None for n in APPROX_SPP}
        conv_man = {n: ref_t / a_t[n] if ref_t else None for n in APPROX_SPP}
        to_a = {n: c_to_a[n] / a_t[n] if c_to_a[n] else None for n in APPROX_SPP}
        out.append("| %s | %.4f | %d, %.2f s, %.4f | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            name, ref_noise, cspp, c_t, c_mae,
            ("%d, %.2f s, %.4f" % (w_spp, w_t, w_mae)) if w_spp else "not reached by %d spp" % PATH_LADDER[-1],
            ("**%.1fx** (%s)" % (sp_ratio, "met" if sp_ratio >= 5 else "missed")) if sp_ratio else "-",
            ("Cycles %.2f s, wisp %.2f s: %.1fx" % (c_cpu, w_cpu, cpu_ratio)) if cpu_ratio else "-",
            "; ".join("%d spp: %.2f s, %.4f (MAE <= 0.02: %s)" % (n, a_t[n], a_mae[n],
                                                                  met(a_mae[n], 0.02, higher=False))
                      for n in APPROX_SPP),
            "; ".join(("%d spp: **%.0fx** (%s)" % (n, conv[n], "met" if conv[n] >= 50 and a_mae[n] <= 0.02
                                                    else "missed")) if conv[n] else "-" for n in APPROX_SPP)
            + ("; Cycles %d spp: %.1f s (%d spp took %.2f s)" % (ref_spp, ref_now, 4 * cspp, c_t4)
               if ref_now else ""),
            "; ".join(("%d spp: %.0fx" % (n, conv_man[n])) if conv_man[n] else "-" for n in APPROX_SPP)
            + ("; Cycles %d spp, %.0f s" % (ref_spp, ref_t) if ref_t else ""),
            "; ".join(("%d spp: %.2fx" % (n, to_a[n])) if to_a[n] else "-" for n in APPROX_SPP),
            "; ".join("%d spp: %.2fx (%s)" % (n, a_cost[n], "met" if a_cost[n] <= 3 else "missed")
                      for n in APPROX_SPP)))
        summ.append({"scene": name, "path_speedup": sp_ratio, "path_speedup_cpu": cpu_ratio,
                     "approx_vs_converged": {str(n): conv[n] for n in APPROX_SPP},
                     "approx_vs_converged_manifest": {str(n): conv_man[n] for n in APPROX_SPP},
                     "approx_vs_same_mae": {str(n): to_a[n] for n in APPROX_SPP},
                     "approx_mae": {str(n): a_mae[n] for n in APPROX_SPP},
                     "approx_vs_single": {str(n): a_cost[n] for n in APPROX_SPP}})
    out.append("\nThe converged Cycles time of the target's column is this run's: Cycles' render time "
               "at the timed spp and at 4 times it, fitted as a + b spp and read at the reference's spp. "
               "The manifest's column divides the time the references took when they were rendered "
               "(tests/cycles/make_references.py, under another load) by this run's: it is not a "
               "same-run ratio and moves with the two loads.\n")
    SUMMARY["light_cycles"] = summ


def sec_vdb(args, out):
    out.append("## OpenVDB vdb_render vs wisp: fog sphere\n")
    if not shutil.which("vdb_render"):
        out.append("not available (vdb_render is not installed: Debian libopenvdb-tools)\n")
        return
    why = wisp_ok(args, "render") or wisp_ok(args, "import")
    if why:
        out.append("not available (%s)\n" % why)
        return
    dim, res = args.vdb_dim, args.vdb_res
    vdb = os.path.join(WORK, "fog_sphere.vdb")
    try:
        if shutil.which("vdb_tool"):
            run(["vdb_tool", "-sphere", "dim=%d" % dim, "radius=1", "-ls2fog", "-write", vdb])
            made = "`vdb_tool -sphere dim=%d radius=1 -ls2fog` (123 active voxels across at dim 128)" % dim
        else:
            raise Failed("vdb_tool is not installed")
    except Failed as e:
        out.append("not available (%s)\n" % e)
        return
    voxel = 2.0 / dim
    try:  # the grid's own voxel size (vdb_tool fits the narrow band into dim)
        import pyopenvdb
        voxel = pyopenvdb.read(vdb, pyopenvdb.readAllGridMetadata(vdb)[0].name).transform.voxelSize()[0]
    except Exception:  # python3-openvdb missing: the nominal size
        pass
    scene = os.path.join(WORK, "fog_sphere.json")
    try:
        run([args.wisp, "import", vdb, "-o", scene])
    except Failed as e:
        out.append("not available (`wisp import` of a .vdb: %s)\n" % e)
        return
    # vdb_render's defaults made explicit on both sides: camera 4 units from
    # the centre on the view axis, horizontal fov 44.8 degrees, one light of
    # colour 0.7 along (0.3, 0.3, 0), absorption 0.1 and scattering 1.5 per
    # unit density, view step 1 voxel, shadow step 3 voxels, 2 threads.
    vdb_cmd = ["vdb_render", vdb, os.path.join(WORK, "vdb_render.ppm"), "-res", "%dx%d" % (res, res),
               "-cpus", "2", "-step", "1", "-shadowstep", "3", "-translate", "0,0,4",
               "-lookat", "0,0,0", "-fov", "44.8", "-absorb", "0.1,0.1,0.1", "-scatter",
               "1.5,1.5,1.5", "-light", "0.3,0.3,0,0.7,0.7,0.7", "-gain", "0", "-cutoff", "0.005"]
    s = load_scene(scene)
    # Both in the grid's own world coordinates (no axis swap): camera at
    # (0, 0, 4) looking at the centre with +y up, as the vdb_render flags say.
    s["camera"] = {"type": "perspective", "position": [0, 0, 4], "look_at": [0, 0, 0],
                   "up": [0, 1, 0], "fov": 44.8}
    s["image"] = {"width": res, "height": res, "spp": 1}
    s["background"] = [0, 0, 0]
    s["ambient"] = [0, 0, 0]
    s["solids"] = []
    # vdb_render's light direction points towards the light; wisp's is the
    # way the light travels.
    s["lights"] = [{"type": "directional", "direction": [-0.3, -0.3, 0.0], "color": [0.7, 0.7, 0.7]}]
    # vdb_render's coefficients are per voxel of path (RayTracer.h: exp(-sigma
    # d step) with step in voxels): per metre they are sigma / voxel.  Its
    # light "gain" (an unphysical fade of shadow attenuation with distance)
    # is set to 0, so both integrate T sigma_s/sigma_t (1 - exp(-sigma_t ds)).
    for v in s.get("volumes", []):
        v["optics"] = {"absorption": [0.1 / voxel] * 3, "scattering": [1.5 / voxel] * 3,
                       "emission": [0, 0, 0],
                       "extinction": 1, "phase": {"type": "isotropic"}}
    s.setdefault("march", {}).update({"integrator": "exact", "step": voxel, "shadow_step": 3 * voxel,
                                      "shadows": "rays", "jitter": False, "termination": 0.005})
    scene2 = write_scene(s, "fog_sphere_matched.json")
    cmds = {"vdb": vdb_cmd,
            "wisp": [args.wisp, "render", scene2, "--threads", "2", "--quiet", "-o",
                     os.path.join(WORK, "wisp_fog_sphere.pfm")]}
    try:
        r = timed(cmds, args.runs)
    except Failed as e:
        out.append("not available (%s)\n" % e)
        return
    sp = ratio(r, "vdb", "wisp")
    try:
        d = "%.4f" % mad(os.path.join(WORK, "vdb_render.ppm"), os.path.join(WORK, "wisp_fog_sphere.pfm"))
    except (Failed, OSError, ValueError) as e:
        d = "- (%s)" % e
    out.append("Grid: %s, voxel %.4g m; %dx%d, 2 threads, view step 1 voxel, "
               "shadow step 3 voxels, absorption 0.1 and scattering 1.5 per voxel, one directional light, "
               "vdb_render `-gain 0 -cutoff 0.005` (wisp termination 0.005); wisp reads the same .vdb "
               "through `wisp import` and uses its exact integrator.  Image MAD between the two "
               "(vdb_render's 8-bit PPM vs wisp's PFM) in the table; vdb_render stops a shadow ray "
               "once its transmittance is below the cutoff, so its shadows are lighter.\n"
               % (made, voxel, res, res))
    ttable(out, r, [("vdb", "vdb_render", "-"), ("wisp", "wisp", d)], "vdb", 3, "MAD vs vdb_render")
    SUMMARY["vdb"] = {"speedup": sp}


# --------------------------------------------------------------------------

SUMMARY = {}
LAST_CPU = [None]
ALL_SECTIONS = "noise,bake,render,shadow,cache,vdb,light"
WORK = ""


def main():
    global WORK
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", action="append", default=[],
                    help="NAME=DIR of a bench build (repeatable); the first one's wisp command is used")
    ap.add_argument("--out", default=None,
                    help="where to write the results (default bench/RESULTS.md, only for a full run)")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--only", default=ALL_SECTIONS)
    ap.add_argument("--quick", action="store_true", help="one run each, small sizes (a smoke test; "
                    "not for RESULTS.md)")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=360)
    ap.add_argument("--bake-res", type=int, default=256)
    ap.add_argument("--ref-spp", type=int, default=4)
    ap.add_argument("--ref-div", type=float, default=2.0)
    ap.add_argument("--vdb-dim", type=int, default=128)
    ap.add_argument("--vdb-res", type=int, default=512)
    args = ap.parse_args()
    args.variants = [tuple(b.split("=", 1)) for b in args.build]
    if not args.variants:
        sys.exit("bench.py: give at least one --build NAME=DIR")
    if args.quick:
        args.runs, args.width, args.height, args.bake_res = 1, 160, 90, 64
        args.ref_spp, args.vdb_res = 2, 128
    elif args.runs < 5:
        sys.exit("bench.py: --runs must be at least 5 (use --quick for a smoke test)")
    WORK = os.path.abspath(os.path.join(args.variants[0][1], "work-quick" if args.quick else "work"))
    os.makedirs(WORK, exist_ok=True)
    args.wisp = os.path.abspath(os.path.join(args.variants[0][1], "wisp", "wisp"))
    args.scene = os.path.join(ROOT, "examples", "default.json")

    T0 = time.perf_counter()
    mc = machine()
    out = ["# wisp benchmark results", "",
           "Written by `bench/run.sh` on %s." % mc["date"], "",
           "| machine | |", "|---|---|",
           "| CPU | %s (%s) |" % (mc["cpu"], mc["flags"]),
           "| cores | %d |" % mc["cores"],
           "| compiler | %s |" % mc["cc"],
           "| POV-Ray | %s |" % mc["povray"],
           "| kernel | Linux %s |" % mc["kernel"],
           "| builds | %s |" % "; ".join("%s: `%s`" % (n, FLAGS.get(n, "?")) for n, _ in args.variants),
           "| load | 1-minute load average %.2f at the start (the machine is shared: "
           "compare ratios, which are taken within one run, rather than absolute times) |" % os.getloadavg()[0],
           "| runs | every time is the median of %d runs; every ratio is taken within one run |" % args.runs,
           ""]
    sections = {"noise": sec_noise, "bake": sec_bake, "render": sec_render,
                "shadow": sec_shadow, "cache": sec_cache, "vdb": sec_vdb, "light": sec_light}
    for name in args.only.split(","):
        t0 = time.perf_counter()
        la0 = os.getloadavg()[0]
        part = []
        try:
            sections[name](args, part)
        except (Failed, subprocess.TimeoutExpired, OSError, ValueError) as e:
            part.append("not available (%s)\n" % e)
        la1 = os.getloadavg()[0]
        if max(la0, la1) > 1.5 * (os.cpu_count() or 1):
            part.append("*Load average %.1f -> %.1f on %d cores during this section: other "
                        "processes held most of the CPU, so wall times and thread scaling here "
                        "are not representative; CPU-time figures and same-run ratios of "
                        "single-threaded work hold up better.*\n" % (la0, la1, os.cpu_count()))
        part.append("<!-- %s: %.0f s; load average before %.2f, after %.2f -->\n" % (
            name, time.perf_counter() - t0, la0, la1))
        print("\n".join(part), flush=True)
        out.extend(part)
    out.append("Whole run: %.1f minutes (the build not included)." % ((time.perf_counter() - T0) / 60))
    text = "\n".join(out) + "\n"
    full = args.only == ALL_SECTIONS
    if args.out is None and full and not args.quick:
        args.out = os.path.join(ROOT, "bench", "RESULTS.md")
    if args.out:
        tmp = args.out + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, args.out)
        print("bench: wrote %s" % args.out)


FLAGS = {"O2": "-O2", "native": "-O2 -march=native", "release": "CMake Release, -O3"}

if __name__ == "__main__":
    main()
