#!/usr/bin/env python3
"""Times bop_toolkit's pose error computation against gtforge's on the same inputs, in one run.

  bench_bop_toolkit.py DATASET PRED.csv BOP_TOOLKIT_DIR --gtforge BUILD/tools/gtforge
                       --module BUILD/python [--split S] [-j 2]

A measurement tool (not a test). bop_toolkit runs unmodified and in-process, set up exactly as
scripts/compare_bop_toolkit.py sets it up (its helpers are reused): its own
scripts/eval_calc_errors.py once per error type (vsd, mssd, mspd, add, adi), as eval_bop19_pose.py
calls it (n_top -1, max_sym_disc_step 0.01, one worker). Its pose_error functions are wrapped
with timers, so each type's time is split into:
  - the error math: the time inside pose_error.<type> (for vsd minus the renders, see below);
  - the whole script: start-up (models, symmetries, GT, results, depth images) and JSON output.
VSD's depth images are rendered by gtforge.render_depth (bop_toolkit's vispy/OpenGL renderer does
not run here); their time is taken out, so bop_toolkit's VSD figure is its numpy VSD math alone,
a LOWER bound on what bop_toolkit really costs (it must also render both poses per pair).

gtforge: `gtforge bench eval-pose --pred PRED.csv` on the same dataset (each error type over the
same estimate-GT pairs with the same shortcuts, 1 and -j threads, after start-up) and the whole
`gtforge eval pose` command (start-up, all errors, scores, outputs, plots) on 1 and -j threads.
Prints estimates per second per type and the ratios, excluding and including start-up.
Needs numpy and scipy (Debian: python3-numpy python3-scipy), PIL for the depth PNGs.
"""
import argparse
import glob
import json
import logging
import os
import re
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in scripts/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_bop_toolkit as cbt  # noqa: E402  (its bop_toolkit set-up, reused)

ERROR_TYPES = ["vsd", "mssd", "mspd", "add", "adi"]
GTFORGE_NAMES = {"vsd": "VSD counts w/o renders", "mssd": "MSSD", "mspd": "MSPD", "add": "ADD",
                 "adi": "ADD-S (k-d tree)"}
VSD_TAUS = [0.05 * (i + 1) for i in range(10)]  # np.arange(0.05, 0.51, 0.05), eval_bop19_pose.py


class Timers:
    """Seconds spent inside wrapped functions, by name."""

    def __init__(self):
        self.seconds = {}

    def wrap(self, owner, attr, name):
        fn = getattr(owner, attr)

        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.seconds[name] = self.seconds.get(name, 0.0) + time.perf_counter() - start
        setattr(owner, attr, timed)


def run_bop_toolkit(a, scratch):
    """{error type: (estimates, pairs, math seconds, script seconds)} from eval_calc_errors.py."""
    sys.path.insert(0, os.path.abspath(a.bop_toolkit_dir))
    cbt.stub_missing_image_io(read_depth=True)
    from bop_toolkit_lib import misc, pose_error
    scene_ids = cbt.point_dataset_params_at(a.dataset, a.split)
    cbt.render_with_gtforge(a.module)
    timers = Timers()
    for t in ERROR_TYPES:
        timers.wrap(pose_error, t, t)
    timers.wrap(cbt.GtforgeDepthRenderer, "render_object", "renders")
    targets = cbt.targets_file(a.dataset, a.split, scene_ids, scratch)
    name = "gtforge_cmp-test"  # METHOD_DATASET-SPLIT; dataset "cmp" as --vsd_deltas names it
    os.symlink(os.path.abspath(a.pred_csv), os.path.join(scratch, name + ".csv"))
    log = open(os.path.join(scratch, "bop_toolkit.log"), "w")
    logging.basicConfig(stream=log, level=logging.INFO, force=True)
    script = os.path.join(os.path.abspath(a.bop_toolkit_dir), "scripts", "eval_calc_errors.py")
    out = {}
    for t in ERROR_TYPES:
        extra = (["--renderer_type=gtforge", "--vsd_deltas=cmp:15", "--vsd_taus=" + ",".join(map(str, VSD_TAUS)),
                  "--vsd_normalized_by_diameter=1"] if t == "vsd" else [])
        eval_path = os.path.join(scratch, "eval_" + t)
        before = dict(timers.seconds)
        start = time.perf_counter()
        cbt.run_script(script, ["--targets_filename=" + targets, "--eval_path=" + eval_path, "--n_top=-1",
                                "--error_type=" + t, "--result_filenames=" + name + ".csv", "--results_path=" + scratch,
                                "--max_sym_disc_step=0.01", "--skip_missing=1", "--num_workers=1"] + extra, log)
        wall = time.perf_counter() - start
        spent = {k: v - before.get(k, 0.0) for k, v in timers.seconds.items()}
        math_s = spent.get(t, 0.0) - (spent.get("renders", 0.0) if t == "vsd" else 0.0)
        estimates = pairs = 0
        sig = misc.get_error_signature(t, -1, vsd_delta=15.0, vsd_tau=VSD_TAUS[0]) if t == "vsd" else \
            misc.get_error_signature(t, -1)
        for path in glob.glob(os.path.join(eval_path, name, sig, "errors_*.json")):
            entries = cbt.load_json(path)
            estimates += len(entries)
            pairs += sum(len(e["errors"]) for e in entries)
        out[t] = (estimates, pairs, math_s, wall, spent.get("renders", 0.0))
        print("  bop_toolkit {:5s} {:5d} estimates {:5d} pairs: math {:8.3f} s{}, script {:8.3f} s".format(
            t, estimates, pairs, math_s, " (+ {:.3f} s gtforge renders, not counted)".format(spent["renders"])
            if t == "vsd" else "", wall), flush=True)
    return out


def run_gtforge(a, scratch):
    bench = subprocess.run([a.gtforge, "bench", "eval-pose", "--dataset", a.dataset, "--split", a.split,
                            "--pred", a.pred_csv, "-j", str(a.threads)], check=True, capture_output=True, text=True)
    print("  gtforge bench eval-pose output:\n    " + bench.stdout.rstrip().replace("\n", "\n    "))
    rates, whole = {}, {}
    for line in bench.stdout.splitlines():
        m = re.match(r"^  (\S.*?)\s{2,}(\d+) est/s\s+(?:(\d+) est/s)?", line)
        if m:
            rates[m.group(1)] = (float(m.group(2)), float(m.group(3)) if m.group(3) else None)
        m = re.match(r"^\s+(\d+) thread\(s\):\s+(\d+) estimates/s", line)
        if m:
            whole[int(m.group(1))] = float(m.group(2))
    commands = {}
    for threads in sorted({1, a.threads}):
        out = os.path.join(scratch, "gtforge_eval_j{}".format(threads))
        start = time.perf_counter()
        subprocess.run([a.gtforge, "eval", "pose", "--dataset", a.dataset, "--split", a.split, "--pred", a.pred_csv,
                        "-o", out, "-j", str(threads)], check=True, capture_output=True)
        commands[threads] = time.perf_counter() - start
    return rates, whole, commands


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dataset")
    p.add_argument("pred_csv")
    p.add_argument("bop_toolkit_dir")
    p.add_argument("--gtforge", required=True, help="the gtforge binary")
    p.add_argument("--module", required=True, help="the folder holding the built gtforge Python module")
    p.add_argument("--split", default="train_pbr")
    p.add_argument("-j", "--threads", type=int, default=2)
    a = p.parse_args()
    a.dataset = os.path.abspath(a.dataset)
    scratch = tempfile.mkdtemp(prefix="bopbench-")
    print("scratch folder: " + scratch)
    print("bop_toolkit (one worker, its eval_calc_errors.py per type):", flush=True)
    bop = run_bop_toolkit(a, scratch)
    print("gtforge:", flush=True)
    rates, whole, commands = run_gtforge(a, scratch)
    n = bop["mssd"][0]
    j = a.threads
    print("\nestimates per second ({} estimates evaluated by both; ratio = gtforge / bop_toolkit):".format(n))
    print("{:6s} {:>12s} {:>12s} {:>12s} {:>8s} {:>8s}".format("error", "bop_toolkit", "gtforge 1t",
                                                             "gtforge {}t".format(j), "ratio 1t", "ratio {}t".format(j)))
    for t in ERROR_TYPES:
        estimates, _, math_s, _, _ = bop[t]
        ref = estimates / math_s
        g1, gj = rates[GTFORGE_NAMES[t]]
        gj = gj if gj is not None else float("nan")
        print("{:6s} {:12.1f} {:12.1f} {:12.1f} {:8.1f} {:8.1f}".format(t, ref, g1, gj, g1 / ref, gj / ref))
    g1, gj = rates["VSD (2 renders + counts)"]
    ref = bop["vsd"][0] / bop["vsd"][2]
    print("{:6s} {:12.1f} {:12.1f} {:12.1f} {:8.1f} {:8.1f}   (gtforge VSD with its 2 renders per pair; "
          "bop_toolkit's without)".format("vsd+r", ref, g1, gj, g1 / ref, gj / ref))
    math_total = sum(v[2] for v in bop.values())
    print("all 5  {:12.1f} {:12.1f} {:12.1f} {:8.1f} {:8.1f}   (bop_toolkit: sum of the 5 types' math; gtforge: "
          "its whole error pass, all types with renders)".format(n / math_total, whole[1], whole.get(j, float("nan")),
                                                                 whole[1] * math_total / n,
                                                                 whole.get(j, float("nan")) * math_total / n))
    bop19_math = sum(bop[t][2] for t in ("vsd", "mssd", "mspd"))
    bop19_g = [sum(n / rates[name][k] for name in ("VSD (2 renders + counts)", "MSSD", "MSPD")) for k in (0, 1)]
    print("bop19  {:12.1f} {:12.1f} {:12.1f} {:8.1f} {:8.1f}   (vsd, mssd, mspd, what AR needs: bop_toolkit's math; "
          "gtforge's per-type times, VSD with its renders)".format(n / bop19_math, n / bop19_g[0], n / bop19_g[1],
                                                                   bop19_math / bop19_g[0], bop19_math / bop19_g[1]))
    script_total = sum(v[3] for v in bop.values())
    print("\nincluding start-up and output: bop_toolkit's 5 eval_calc_errors.py runs {:.2f} s ({:.1f} est/s; its VSD "
          "run includes {:.2f} s of gtforge renders)".format(script_total, n / script_total, bop["vsd"][4]))
    for threads, s in commands.items():
        print("  gtforge eval pose -j {} (errors, scores, outputs, plots): {:.2f} s ({:.1f} est/s), {:.1f}x".format(
            threads, s, n / s, script_total / s))
    bop19 = sum(bop[t][3] for t in ("vsd", "mssd", "mspd"))
    print("\nbop_toolkit here, bop19's three types (vsd, mssd, mspd) with start-up: {:.4f} s per estimate "
          "(+ its own renders); published T-LESS: 2238.1 s / 7000 estimates = {:.4f} s per estimate".format(
              bop19 / n, 2238.1 / 7000))
    return 0


if __name__ == "__main__":
    sys.exit(main())
