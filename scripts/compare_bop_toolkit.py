#!/usr/bin/env python3
"""Runs bop_toolkit's own scripts/eval_calc_errors.py and scripts/eval_calc_scores.py on a BOP
dataset and a BOP19 results CSV, and compares their per-estimate errors and recalls with what
`gtforge eval pose` wrote for the same inputs (errors.csv, scores.json). A measurement tool for
docs/eval_pose.md, not a test: bop_toolkit cannot be vendored, so no CTest runs it.

  compare_bop_toolkit.py DATASET PRED.csv GTFORGE_OUT BOP_TOOLKIT_DIR [--split S] [--tol 1e-6]
                         [--vsd BUILD/python]

Needs numpy and scipy (Debian: python3-numpy python3-scipy). bop_toolkit is run unmodified, in
this process, as eval_bop19_pose.py would run it (n_top = -1, visib_gt_min = -1,
max_sym_disc_step = 0.01, one worker), with three things put in place around it:
  - dataset_params.get_split_params / get_model_params return this dataset's paths, scene ids,
    object ids and image size (they only know the official BOP datasets by name); the objects
    with any symmetry in models_info are its "symmetric_obj_ids" (used by the "ad" error only);
  - `imageio.v2` and `png`, which bop_toolkit_lib.inout imports for image files only, are
    replaced by modules that raise if used, when Debian's python lacks them; with --vsd the
    `imageio.v2` stand-in reads the depth PNGs (inout.load_depth) with PIL (python3-pil);
  - the estimation targets are DATASET/test_targets_bop19.json, else every GT with
    visib_fract >= 0.1 counted per image and object (gtforge's rule), written to a scratch file.
  - with --vsd (the folder holding the built `gtforge` Python module), VSD too: bop_toolkit's
    renderer.create_renderer returns a depth renderer whose render_object(obj_id, R, t, fx, fy,
    cx, cy) is gtforge.render_depth, i.e. gtforge's Embree render exactly as `gtforge eval pose`
    renders for VSD (bop_toolkit's own vispy/OpenGL renderer is not available here), so any
    difference is in the VSD computation, not in the renders. eval_calc_errors.py runs with
    error_type vsd, delta 15 mm, bop19's taus, normalized by the diameter, cost "step"; and
    eval_calc_scores.py for each of the 10 x 10 (tau, threshold) settings, as eval_bop19_pose.py.
Exit status 0 when every error and recall agrees to --tol (absolute, or relative to the
reference's magnitude when that is above 1), 1 otherwise.
"""
import argparse
import contextlib
import csv
import json
import logging
import math
import os
import runpy
import sys
import tempfile
import types

# bop error type -> gtforge errors.csv column
ERROR_COLUMNS = {"mssd": "mssd_mm", "mspd": "mspd_px", "add": "add_mm", "adi": "adi_mm",
                 "proj": "proj_px", "re": "re_deg", "te": "te_mm"}


def read_png_with_pil(path):
    import numpy as np
    from PIL import Image
    with Image.open(path) as im:
        return np.array(im)


def stub_missing_image_io(read_depth):
    for name in ("imageio.v2", "png"):
        try:
            __import__(name)
        except ImportError:
            def refuse(attr, name=name):
                raise RuntimeError("{} is stubbed by compare_bop_toolkit.py (no images read)".format(name))
            module = types.ModuleType(name)
            module.__getattr__ = refuse
            if name == "imageio.v2" and read_depth:
                module.imread = read_png_with_pil
            sys.modules[name] = module
            if name == "imageio.v2":
                parent = sys.modules.get("imageio") or types.ModuleType("imageio")
                parent.v2 = module
                sys.modules["imageio"] = parent
            print("note: stubbed the import of {} (image I/O only{})".format(
                name, "; imread by PIL" if name == "imageio.v2" and read_depth else ""))


def load_json(path):
    with open(path) as f:
        return json.load(f)


def point_dataset_params_at(dataset, split):
    from bop_toolkit_lib import dataset_params
    info = load_json(os.path.join(dataset, "models", "models_info.json"))
    camera = load_json(os.path.join(dataset, "camera.json"))
    split_path = os.path.join(dataset, split)
    scene_ids = sorted(int(d) for d in os.listdir(split_path) if d.isdigit())
    obj_ids = sorted(int(k) for k in info)
    symmetric = [o for o in obj_ids if info[str(o)].get("symmetries_discrete") or
                 info[str(o)].get("symmetries_continuous")]
    scene_file = os.path.join(split_path, "{scene_id:06d}", "").replace("{", "{{").replace("}", "}}") + "{}"

    def split_params(datasets_path, dataset_name, split_name, split_type=None):
        return {"name": dataset_name, "split": split, "split_type": None, "base_path": dataset,
                "split_path": split_path, "scene_ids": scene_ids, "im_size": (camera["width"], camera["height"]),
                "eval_modality": None, "eval_sensor": None,
                "supported_error_types": ["ad", "add", "adi", "mssd", "mspd", "proj", "re", "te", "rete", "vsd"],
                "scene_gt_tpath": scene_file.format("scene_gt.json"),
                "scene_gt_info_tpath": scene_file.format("scene_gt_info.json"),
                "scene_camera_tpath": scene_file.format("scene_camera.json"),
                "depth_tpath": scene_file.format(os.path.join("depth", "{im_id:06d}.png"))}

    def model_params(datasets_path, dataset_name, model_type=None):
        return {"obj_ids": obj_ids, "symmetric_obj_ids": symmetric,
                "model_tpath": os.path.join(dataset, "models", "obj_{obj_id:06d}.ply"),
                "models_info_path": os.path.join(dataset, "models", "models_info.json")}

    dataset_params.get_split_params = split_params
    dataset_params.get_model_params = model_params
    return scene_ids


class GtforgeDepthRenderer:
    """bop_toolkit's renderer interface (mode "depth"), rendering with gtforge.render_depth."""
    total_renders = 0

    def __init__(self, gtforge, width, height):
        self.gtforge, self.width, self.height, self.models = gtforge, width, height, {}

    def add_object(self, obj_id, model_path, **kwargs):
        self.models[obj_id] = model_path

    def render_object(self, obj_id, R, t, fx, fy, cx, cy):
        import numpy as np
        K = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]], dtype=np.float64)
        GtforgeDepthRenderer.total_renders += 1
        return {"depth": self.gtforge.render_depth(self.models[obj_id], np.asarray(R, dtype=np.float64),
                                                   np.asarray(t, dtype=np.float64).reshape(3), K,
                                                   self.width, self.height)}


def render_with_gtforge(module_dir):
    sys.path.insert(0, os.path.abspath(module_dir))
    import gtforge
    from bop_toolkit_lib.rendering import renderer

    def create_renderer(width, height, renderer_type="cpp", mode="rgb+depth", **kwargs):
        if renderer_type != "gtforge" or mode != "depth":
            raise ValueError("compare_bop_toolkit.py: only the gtforge depth renderer is available")
        return GtforgeDepthRenderer(gtforge, width, height)

    renderer.create_renderer = create_renderer
    print("VSD renders: gtforge.render_depth from " + os.path.abspath(gtforge.__file__))


def targets_file(dataset, split, scene_ids, scratch):
    own = os.path.join(dataset, "test_targets_bop19.json")
    if os.path.exists(own):
        return own
    targets = []
    for scene in scene_ids:
        info = load_json(os.path.join(dataset, split, "{:06d}".format(scene), "scene_gt_info.json"))
        gt = load_json(os.path.join(dataset, split, "{:06d}".format(scene), "scene_gt.json"))
        for im in sorted(gt, key=int):
            counts = {}
            for g, gi in zip(gt[im], info[im]):
                if gi["visib_fract"] >= 0.1:
                    counts[g["obj_id"]] = counts.get(g["obj_id"], 0) + 1
            targets += [{"scene_id": scene, "im_id": int(im), "obj_id": o, "inst_count": n}
                        for o, n in sorted(counts.items())]
    path = os.path.join(scratch, "targets.json")
    with open(path, "w") as f:
        json.dump(targets, f)
    return path


def run_script(path, args, log):
    saved = sys.argv
    sys.argv = [path] + args
    try:
        with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
            runpy.run_path(path, run_name="__main__")
    finally:
        sys.argv = saved


def est_ids_of_lines(pred_csv):
    """CSV line number -> (scene, im, obj, index among that image and object's rows), the est_id
    of eval_calc_errors.py (its estimates per image and object, in file order)."""
    result, seen = {}, {}
    with open(pred_csv) as f:
        for number, line in enumerate(f, 1):
            if number == 1 and "scene_id,im_id,obj_id,score,R,t,time" in line:
                continue
            e = line.split(",")
            key = (int(e[0]), int(e[1]), int(e[2]))
            result[number] = key + (seen.get(key, 0),)
            seen[key] = seen.get(key, 0) + 1
    return result


class Diff:
    def __init__(self, tol):
        self.tol, self.max_abs, self.max_rel, self.count, self.bad = tol, 0.0, 0.0, 0, []

    def add(self, what, ours, ref):
        self.count += 1
        if math.isinf(ours) or math.isinf(ref):
            if ours != ref:
                self.bad.append("{}: gtforge {} bop_toolkit {}".format(what, ours, ref))
            return
        d = abs(ours - ref)
        self.max_abs = max(self.max_abs, d)
        self.max_rel = max(self.max_rel, d / max(abs(ref), 1e-300))
        if d > self.tol * max(1.0, abs(ref)):
            self.bad.append("{}: gtforge {!r} bop_toolkit {!r}".format(what, ours, ref))

    def line(self, name):
        return "{:24s} {:6d} values  max abs {:.3g}  max rel {:.3g}  {}".format(
            name, self.count, self.max_abs, self.max_rel, "ok" if not self.bad else "DIFFERS ({})".format(len(self.bad)))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dataset")
    p.add_argument("pred_csv")
    p.add_argument("gtforge_out")
    p.add_argument("bop_toolkit_dir")
    p.add_argument("--split", default="train_pbr")
    p.add_argument("--tol", type=float, default=1e-6)
    p.add_argument("--vsd", metavar="MODULE_DIR", help="also VSD, rendered by the gtforge module in MODULE_DIR")
    a = p.parse_args()
    dataset, pred = os.path.abspath(a.dataset), os.path.abspath(a.pred_csv)
    sys.path.insert(0, os.path.abspath(a.bop_toolkit_dir))
    stub_missing_image_io(read_depth=bool(a.vsd))
    import numpy as np
    from bop_toolkit_lib import misc
    scene_ids = point_dataset_params_at(dataset, a.split)
    if a.vsd:
        render_with_gtforge(a.vsd)
    scripts = os.path.join(os.path.abspath(a.bop_toolkit_dir), "scripts")

    scratch = tempfile.mkdtemp(prefix="bopcmp-")
    targets = targets_file(dataset, a.split, scene_ids, scratch)
    result_name = "gtforge_cmp-test"  # METHOD_DATASET-SPLIT, as parse_result_filename wants
    os.symlink(pred, os.path.join(scratch, result_name + ".csv"))
    eval_path = os.path.join(scratch, "eval")
    log = open(os.path.join(scratch, "bop_toolkit.log"), "w")
    logging.basicConfig(stream=log, level=logging.INFO, force=True)
    print("bop_toolkit scratch folder: {} (its log: bop_toolkit.log)".format(scratch))
    common = ["--targets_filename=" + targets, "--eval_path=" + eval_path]

    def calc_errors(error_type, extra=()):
        run_script(os.path.join(scripts, "eval_calc_errors.py"), common + [
            "--n_top=-1", "--error_type=" + error_type, "--result_filenames=" + result_name + ".csv",
            "--results_path=" + scratch, "--max_sym_disc_step=0.01", "--skip_missing=1", "--num_workers=1"]
            + list(extra), log)
        if error_type == "vsd":
            return None  # one folder per tau
        return os.path.join(result_name, misc.get_error_signature(error_type, -1))

    def recall(error_dir, error_type, th):
        run_script(os.path.join(scripts, "eval_calc_scores.py"), common + [
            "--error_dir_paths=" + error_dir, "--visib_gt_min=-1",
            "--correct_th_{}={}".format(error_type, ",".join(map(str, th)))], log)
        path = os.path.join(eval_path, error_dir, "scores_{}.json".format(misc.get_score_signature(th, -1)))
        return load_json(path)["recall"]

    # Errors, per estimate and GT.
    lines = est_ids_of_lines(pred)
    ours = {}
    with open(os.path.join(a.gtforge_out, "errors.csv")) as f:
        for row in csv.DictReader(f):
            key = lines[int(row["csv_line"])] + (int(row["gt_id"]),)
            ours[key] = row
    error_dirs, failed = {}, False

    def compare_errors(error_dir, column):
        diff, keys = Diff(a.tol), set()
        for scene in scene_ids:
            path = os.path.join(eval_path, error_dir, "errors_{:06d}.json".format(scene))
            if not os.path.exists(path):
                continue
            for e in load_json(path):
                for gt_id, values in e["errors"].items():
                    key = (e["scene_id"], e["im_id"], e["obj_id"], e["est_id"], int(gt_id))
                    keys.add(key)
                    if key not in ours:
                        diff.bad.append("{}: evaluated by bop_toolkit only".format(key))
                        continue
                    diff.add(str(key), float(ours[key][column]), float(values[0]))
        diff.bad += ["{}: evaluated by gtforge only".format(k) for k in set(ours) - keys]
        print(diff.line(column))
        for b in diff.bad[:5]:
            print("  " + b)
        return bool(diff.bad)

    print("\nerrors (per estimate and GT of its object), gtforge errors.csv vs bop_toolkit eval_calc_errors.py:")
    for error_type, column in ERROR_COLUMNS.items():
        error_dirs[error_type] = calc_errors(error_type)
        failed |= compare_errors(error_dirs[error_type], column)
    vsd_taus = [float(t) for t in np.arange(0.05, 0.51, 0.05)]  # eval_bop19_pose.py's
    vsd_dirs = []
    if a.vsd:
        calc_errors("vsd", ["--renderer_type=gtforge", "--vsd_deltas=cmp:15",
                            "--vsd_taus=" + ",".join(map(str, vsd_taus)), "--vsd_normalized_by_diameter=1"])
        print("(VSD: bop_toolkit's pose_error.vsd rendered {} depth images with gtforge.render_depth)".format(
            GtforgeDepthRenderer.total_renders))
        for i, tau in enumerate(vsd_taus):
            vsd_dirs.append(os.path.join(result_name, misc.get_error_signature("vsd", -1, vsd_delta=15.0, vsd_tau=tau)))
            failed |= compare_errors(vsd_dirs[-1], "vsd_tau{:.2f}".format(tau))

    # Scores: the bop19 recalls per threshold, and the accuracies at one threshold.
    scores = load_json(os.path.join(a.gtforge_out, "scores.json"))
    error_dirs["ad"] = calc_errors("ad")
    error_dirs["proj5"] = error_dirs["proj"]
    error_dirs["rete"] = calc_errors("rete")
    checks = [("mssd", "mssd", [[th] for th in np.arange(0.05, 0.51, 0.05)], "bop19_average_recall_mssd"),
              ("mspd", "mspd", [[th] for th in np.arange(5, 51, 5)], "bop19_average_recall_mspd"),
              ("add_s", "ad", [[0.1]], "add_s_accuracy"),
              ("proj", "proj", [[5.0]], "proj_accuracy"),
              ("5cm5deg", "rete", [[5.0, 50.0]], "5cm5deg_accuracy")]  # rete's te is in mm
    print("\nscores, gtforge scores.json vs bop_toolkit eval_calc_scores.py (+ the mean eval_bop19_pose.py takes):")
    for metric, error_type, ths, key in checks:
        refs = [recall(error_dirs[error_type], error_type, th) for th in ths]
        diff = Diff(a.tol)
        for th, ours_r, ref_r in zip(ths, scores["metrics"][metric]["recall"], refs):
            diff.add("{} recall at {}".format(metric, th), ours_r, ref_r)
        diff.add(key, scores[key], float(np.mean(refs)))
        print(diff.line(key) + "  gtforge {:.12f} bop_toolkit {:.12f}".format(scores[key], float(np.mean(refs))))
        for b in diff.bad[:5]:
            print("  " + b)
        failed |= bool(diff.bad)
    if a.vsd:  # eval_bop19_pose.py: the mean recall over the 10 taus x 10 thresholds
        diff, refs = Diff(a.tol), []
        for i, (error_dir, tau) in enumerate(zip(vsd_dirs, vsd_taus)):
            for j, th in enumerate(vsd_taus):
                refs.append(recall(error_dir, "vsd", [th]))
                diff.add("vsd recall at tau {} th {}".format(tau, th), scores["metrics"]["vsd"]["recall"][i][j], refs[-1])
        key = "bop19_average_recall_vsd"
        diff.add(key, scores[key], float(np.mean(refs)))
        print(diff.line(key) + "  gtforge {:.12f} bop_toolkit {:.12f}".format(scores[key], float(np.mean(refs))))
        for b in diff.bad[:5]:
            print("  " + b)
        failed |= bool(diff.bad)
    print("\n" + ("all agree to {}".format(a.tol) if not failed else "DIFFERENCES above {}".format(a.tol)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
