"""Noise at equal time of two gtforge binaries' render mode "path" on the same frame (a measurement, not a CI test).

Renders one frame of a mode-path spec (cycles_compare.py's comparison spec: one scene, one frame, no
distractors, fixed materials) with each binary at each --spp and at --ref-spp (its own reference).
An n-spp image is a prefix of the same binary's N-spp reference (the same per-pixel streams), so
its error, the RMSE (sRGB in [0, 1], all pixels and channels) against the reference, is corrected
by 1 / sqrt(1 - n / N), as cycles_compare.py does. Times are whole `gtforge render` commands,
alternating the binaries so that both see the same load; the spp-independent part (loading, BVH,
the exact depth / mask pass, writing) is measured at 1 spp and subtracted. Efficiency =
1 / (error^2 x render time): the ratio after / before is how many times less render time the
--after binary needs for the same noise.

  /usr/bin/python3 scripts/path_efficiency.py --before OLD/gtforge --after build/tools/gtforge \\
      [--spec samples/scene_path.json] [--scale 0.5] [--spp 16 32] [--ref-spp 512] [--threads 2]
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402

import cycles_compare as cc  # noqa: E402


def render(binary, spec, out, threads):
    a = argparse.Namespace(gtforge=binary, threads=threads)
    spec_path = cc.write_json(out + ".json", spec)
    seconds, scene_dir = cc.run_gtforge(a, spec_path, out)
    return seconds, cc.load(os.path.join(scene_dir, "rgb", "000000.png"))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--before", required=True)
    p.add_argument("--after", required=True)
    p.add_argument("--spec", default=os.path.join(cc.HERE, "..", "samples", "scene_path.json"))
    p.add_argument("--out", default="/tmp/path_efficiency")
    p.add_argument("--scale", type=float, default=0.5)
    p.add_argument("--spp", type=int, nargs="+", default=[16, 32])
    p.add_argument("--ref-spp", type=int, default=512)
    p.add_argument("--threads", type=int, default=2)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    spec_dir = os.path.dirname(os.path.abspath(a.spec))
    spec = json.load(open(a.spec))
    N = a.ref_spp
    binaries = {"before": a.before, "after": a.after}
    refs, fixed = {}, {}
    for name, binary in binaries.items():
        ref_s, refs[name] = render(binary, cc.comparison_spec(spec, spec_dir, N, a.scale), os.path.join(a.out, name + "_ref"), a.threads)
        print("reference: %s at %d spp, %dx%d, %.1f s" % (name, N, refs[name].shape[1], refs[name].shape[0], ref_s))
        fixed[name] = render(binary, cc.comparison_spec(spec, spec_dir, 1, a.scale), os.path.join(a.out, name + "_1"), a.threads)[0]
    rows = {}
    for n in a.spp:
        s = cc.comparison_spec(spec, spec_dir, n, a.scale)
        for name, binary in binaries.items():  # alternating
            seconds, img = render(binary, s, os.path.join(a.out, "%s_%d" % (name, n)), a.threads)
            rows[(name, n)] = (seconds, float(np.mean((img - refs[name]) ** 2)))
    result = {"ref_spp": N, "scale": a.scale, "fixed_s": fixed, "rows": []}
    print("1-spp command (fixed cost): before %.2f s, after %.2f s" % (fixed["before"], fixed["after"]))
    for n in a.spp:
        eff = {}
        for name in binaries:
            seconds, mse = rows[(name, n)]
            err = math.sqrt(mse / (1 - n / N))
            render_s = max(seconds - fixed[name], 1e-3)
            eff[name] = 1 / (err ** 2 * render_s)
            print("%-6s %4d spp: error %.4f  command %.2f s  (render part %.2f s)" % (name, n, err, seconds, render_s))
            result["rows"].append({"binary": name, "spp": n, "error": err, "command_s": seconds, "render_s": render_s})
        ratio = eff["after"] / eff["before"]
        print("       %4d spp: efficiency after / before = %.2f (time for equal noise: %.2fx)" % (n, ratio, 1 / ratio))
    cc.write_json(os.path.join(a.out, "result.json"), result)


if __name__ == "__main__":
    main()
