#!/usr/bin/python3
"""gtforge render mode "path" against Blender Cycles on the same frame (a measurement, not a CI test).

Needs Debian's Blender (a measurement tool, not a gtforge dependency: `apt-get install blender`,
3.4.1 in Debian 12; it runs headless with `blender -b`), numpy and PIL (Debian's /usr/bin/python3).

  /usr/bin/python3 scripts/cycles_compare.py --spec samples/scene_path.json --out /tmp/cmp

1. Writes OUT/spec_full.json: the spec with one scene of one frame, no distractors (gtforge does
   not export their poses), every material range at its middle and no colour jitter (the
   per-object draws are not exported either), spp = --spp; model paths made absolute.
2. Renders it with gtforge into OUT/gtforge (timed: the whole command, ground truth included).
3. Rebuilds the frame in Blender (scripts/cycles_scene.py: camera from scene_camera.json, objects
   from scene_gt.json + models/*.ply, support, lights, environment and materials from the spec)
   and renders it with Cycles: CPU, --spp samples, the same bounces and clamp, no adaptive
   sampling, no denoiser, box pixel filter, view transform Standard, the same exposure, the same
   threads (timed: bpy.ops.render.render, scene sync and BVH included, Blender's start-up not).
4. Prints per-object mean linear colours over gtforge's mask_visib (and the support plane's
   visible pixels), writes OUT/side_by_side.png (gtforge | Cycles | |difference| x 4) and
   OUT/diff.png.
5. Noise (unless --no-noise), at --noise-scale of the resolution: the RMSE (sRGB in [0, 1], all
   pixels and channels) of Cycles at --spp against a Cycles reference at --ref-spp (another seed),
   and of gtforge at --noise-spp against a gtforge reference at --ref-spp. gtforge's n-sample image
   is a prefix of its reference (same per-pixel streams), so its error is RMSE / sqrt(1 - n / N);
   Cycles' reference is independent, so its error is RMSE / sqrt(1 + n / N). The gtforge spp with
   Cycles' error is interpolated (log-log) between the two nearest measured spp, its error measured
   there, then gtforge at that spp and Cycles at --spp are timed at full size, alternating.
Method, unit conversions and the measured differences: docs/path_tracer.md.
"""
import argparse
import copy
import json
import math
import os
import re
import subprocess
import sys
import time

import numpy as np
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))


def comparison_spec(spec, spec_dir, spp, scale=1.0, lambert=False):
    s = copy.deepcopy(spec)
    s["scenes"], s["frames_per_scene"] = 1, 1
    s.pop("distractors", None)
    s.get("placement", {})["num_distractors"] = 0
    for holder in s["models"] + [s.get("support", {})]:
        if "path" in holder:
            holder["path"] = os.path.join(spec_dir, holder["path"])
        if "texture" in holder:
            holder["texture"] = os.path.join(spec_dir, holder["texture"])
        m = holder.get("material", {})
        for key in ("roughness", "metallic"):
            if key + "_range" in m:
                m[key] = 0.5 * sum(m.pop(key + "_range"))
        m.pop("color_jitter", None)
        if lambert:  # the light-unit check: every surface exactly Lambert in both renderers
            holder["material"] = {"roughness": 1.0, "metallic": 0.0, "specular": 0.0}
    env = s["render"].get("environment", {})
    if "map" in env:
        env["map"] = os.path.join(spec_dir, env["map"])
    if s.get("background", {}).get("images"):
        sys.exit("background.images: not rebuilt in Blender; use a background colour for the comparison")
    for m in s["models"]:  # what the BOP export does not carry
        if not m["path"].endswith(".ply"):
            print("note: %s: its own metallic-roughness factors (unless the spec overrides them) and "
                  "normal / bump maps are not rebuilt in Blender" % os.path.basename(m["path"]))
    s["render"]["spp"] = spp
    if scale != 1.0:
        c = s["camera"]
        K = list(c["K"])
        K[0], K[4] = K[0] * scale, K[4] * scale
        K[2], K[5] = (K[2] + 0.5) * scale - 0.5, (K[5] + 0.5) * scale - 0.5
        c["K"], c["width"], c["height"] = K, round(c["width"] * scale), round(c["height"] * scale)
    return s


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f, indent=1)
    return path


def run_gtforge(a, spec_path, out):
    cmd = [a.gtforge, "render", spec_path, "-o", out, "--overwrite", "-q", "-j", str(a.threads)]
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if p.returncode:
        sys.exit("gtforge failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stderr))
    return seconds, os.path.join(out, "train_pbr", "000000")


def run_cycles(a, spec_path, dataset, png, spp, seed):
    cmd = [a.blender, "-b", "--factory-startup", "--python", os.path.join(HERE, "cycles_scene.py"), "--",
           spec_path, dataset, png, str(spp), str(a.threads), str(seed)]
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    m = re.search(r"^CYCLES_RESULT (.*)$", p.stdout, re.M)
    if p.returncode or not m:
        sys.exit("blender failed (%d): %s\n%s\n%s" % (p.returncode, " ".join(cmd), p.stdout[-3000:], p.stderr[-3000:]))
    return json.loads(m.group(1))["render_s"], wall


def load(path):
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.float64) / 255.0


def to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def rmse(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)))


def compare_frame(scene_dir, ours, theirs, out):
    gts = json.load(open(os.path.join(scene_dir, "scene_gt.json")))["0"]
    depth = np.asarray(Image.open(os.path.join(scene_dir, "depth", "000000.png")))
    anything = depth > 0
    objects = np.zeros(depth.shape, bool)
    rows = []
    for i, gt in enumerate(gts):
        mask = np.asarray(Image.open(os.path.join(scene_dir, "mask_visib", "000000_%06d.png" % i))) > 127
        objects |= mask
        rows.append(("gt %d (obj %d)" % (i, gt["obj_id"]), mask))
    rows.append(("support plane", anything & ~objects))
    rows.append(("background", ~anything))
    lin_a, lin_b = to_linear(ours), to_linear(theirs)
    print("\nper-region mean linear RGB (gtforge vs Cycles), relative difference of the luminance:")
    print("%-18s %7s  %-24s %-24s %8s" % ("region", "pixels", "gtforge", "cycles", "diff"))
    lum = np.array([0.2126, 0.7152, 0.0722])
    table = []
    for name, mask in rows:
        if mask.sum() == 0:
            continue
        ma, mb = lin_a[mask].mean(0), lin_b[mask].mean(0)
        d = float((ma - mb) @ lum / max(mb @ lum, 1e-9))
        table.append({"region": name, "pixels": int(mask.sum()), "gtforge": ma.tolist(), "cycles": mb.tolist(), "diff": d})
        print("%-18s %7d  %-24s %-24s %+7.1f%%" % (name, mask.sum(), np.round(ma, 4), np.round(mb, 4), 100 * d))
    diff = np.clip(np.abs(ours - theirs) * 4, 0, 1)
    Image.fromarray((diff * 255).round().astype(np.uint8)).save(os.path.join(out, "diff.png"))
    side = np.concatenate([ours, theirs, diff], axis=1)
    Image.fromarray((side * 255).round().astype(np.uint8)).save(os.path.join(out, "side_by_side.png"))
    print("image RMSE (sRGB, 0..1): %.4f   mean |difference| %.4f" % (rmse(ours, theirs), float(np.abs(ours - theirs).mean())))
    return table


def noise_study(a, spec, spec_dir):
    out = os.path.join(a.out, "noise")
    os.makedirs(out, exist_ok=True)
    N = a.ref_spp
    ref_spec = write_json(os.path.join(out, "spec_ref.json"), comparison_spec(spec, spec_dir, N, a.noise_scale))
    g_ref_s, ref_dir = run_gtforge(a, ref_spec, os.path.join(out, "gtforge_ref"))
    g_ref = load(os.path.join(ref_dir, "rgb", "000000.png"))
    c_ref_s, _ = run_cycles(a, ref_spec, os.path.join(out, "gtforge_ref"), os.path.join(out, "cycles_ref.png"), N, 1)
    c_s, _ = run_cycles(a, ref_spec, os.path.join(out, "gtforge_ref"), os.path.join(out, "cycles.png"), a.spp, 0)
    c_err = rmse(load(os.path.join(out, "cycles.png")), load(os.path.join(out, "cycles_ref.png")))
    c_err /= math.sqrt(1 + a.spp / N)
    w, h = g_ref.shape[1], g_ref.shape[0]
    print("\nnoise at %dx%d (RMSE of sRGB in [0, 1] against the same renderer at %d spp, reference noise removed):" % (w, h, N))
    print("cycles  %4d spp: error %.4f  render %.2f s (reference %.1f s)" % (a.spp, c_err, c_s, c_ref_s))
    errors = {}
    for n in a.noise_spp:
        s, d = run_gtforge(a, write_json(os.path.join(out, "spec_%d.json" % n), comparison_spec(spec, spec_dir, n, a.noise_scale)),
                           os.path.join(out, "gtforge_%d" % n))
        errors[n] = rmse(load(os.path.join(d, "rgb", "000000.png")), g_ref) / math.sqrt(1 - n / N)
        print("gtforge %4d spp: error %.4f  command %.2f s" % (n, errors[n], s))
    # error ~ spp^slope between the two measured spp nearest to Cycles' error (log-log interpolation)
    spps = sorted(errors, key=lambda n: abs(math.log(errors[n] / c_err)))[:2]
    n0, n1 = sorted(spps)
    slope = math.log(errors[n1] / errors[n0]) / math.log(n1 / n0)
    match = max(1, math.ceil(n0 * (c_err / errors[n0]) ** (1 / slope)))
    s, d = run_gtforge(a, write_json(os.path.join(out, "spec_match.json"), comparison_spec(spec, spec_dir, match, a.noise_scale)),
                       os.path.join(out, "gtforge_match"))
    err = rmse(load(os.path.join(d, "rgb", "000000.png")), g_ref) / math.sqrt(1 - match / N)
    print("error ~ spp^%.3f between %d and %d spp: Cycles' %d-spp error at %d spp; measured there: %.4f (Cycles %.4f)" % (
        slope, n0, n1, a.spp, match, err, c_err))
    # Full size, alternating gtforge and Cycles so that both see the same load; medians.
    match_spec = write_json(os.path.join(out, "spec_match_full.json"), comparison_spec(spec, spec_dir, match))
    g_times, c_times = [], []
    for _ in range(a.time_repeats):
        g_times.append(run_gtforge(a, match_spec, os.path.join(out, "gtforge_match_full"))[0])
        c_times.append(run_cycles(a, match_spec, os.path.join(out, "gtforge_match_full"), os.path.join(out, "cycles_full.png"), a.spp, 0)[0])
    g_med, c_med = float(np.median(g_times)), float(np.median(c_times))
    print("full size, alternating, median of %d: gtforge %d spp %.2f s (whole command; runs %s) vs Cycles %d spp %.2f s "
          "(render only; runs %s): %.2fx Cycles' time" % (a.time_repeats, match, g_med, ["%.1f" % t for t in g_times], a.spp,
                                                         c_med, ["%.1f" % t for t in c_times], g_med / c_med))
    return {"cycles_error": c_err, "gtforge_errors": errors, "match_spp": match, "match_error": err,
            "gtforge_match_s": g_times, "cycles_s": c_times}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--spec", default=os.path.join(HERE, "..", "samples", "scene_path.json"))
    p.add_argument("--out", default="/tmp/cycles_compare")
    p.add_argument("--gtforge", default=os.path.join(HERE, "..", "build", "tools", "gtforge"))
    p.add_argument("--blender", default="blender")
    p.add_argument("--spp", type=int, default=50, help="samples per pixel of both renders (default 50)")
    p.add_argument("--threads", type=int, default=2, help="threads of both renderers")
    p.add_argument("--scale", type=float, default=1.0, help="resolution scale of the comparison frame")
    p.add_argument("--lambert", action="store_true",
                   help="light-unit check: every material Lambert (specular 0, metallic 0; Cycles' Diffuse BSDF)")
    p.add_argument("--no-noise", action="store_true", help="skip the noise-matching study")
    p.add_argument("--noise-scale", type=float, default=0.5, help="resolution scale of the noise study")
    p.add_argument("--ref-spp", type=int, default=512, help="spp of both noise references")
    p.add_argument("--noise-spp", type=int, nargs="+", default=[16, 32, 64], help="gtforge spp of the noise study")
    p.add_argument("--time-repeats", type=int, default=2, help="alternating full-size timings of the matched pair")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    spec_dir = os.path.dirname(os.path.abspath(a.spec))
    spec = json.load(open(a.spec))
    if spec.get("render", {}).get("mode") != "path":
        sys.exit("%s: expected render.mode \"path\"" % a.spec)
    full = write_json(os.path.join(a.out, "spec_full.json"), comparison_spec(spec, spec_dir, a.spp, a.scale, a.lambert))
    g_s, scene_dir = run_gtforge(a, full, os.path.join(a.out, "gtforge"))
    c_s, c_wall = run_cycles(a, full, os.path.join(a.out, "gtforge"), os.path.join(a.out, "cycles.png"), a.spp, 0)
    ours = load(os.path.join(scene_dir, "rgb", "000000.png"))
    print("%dx%d, %d spp, %d threads: gtforge %.2f s (whole command), Cycles %.2f s (render; %.2f s with Blender's start-up)" % (
        ours.shape[1], ours.shape[0], a.spp, a.threads, g_s, c_s, c_wall))
    result = {"gtforge_s": g_s, "cycles_s": c_s, "cycles_wall_s": c_wall,
              "regions": compare_frame(scene_dir, ours, load(os.path.join(a.out, "cycles.png")), a.out)}
    if not a.no_noise:
        result["noise"] = noise_study(a, spec, spec_dir)
    write_json(os.path.join(a.out, "result.json"), result)


if __name__ == "__main__":
    main()
