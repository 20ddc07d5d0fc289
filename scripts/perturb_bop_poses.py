#!/usr/bin/env python3
"""Writes a BOP19 results CSV by perturbing a BOP dataset's GT poses (for demos and tests of
`gtforge eval pose`). Python standard library only.

Noise model, per GT annotation of every image of SPLIT (independently, seeded by --seed):
  - dropped (no estimate) with probability --drop;
  - rotation: R_est = Rot(a, theta) R_gt, a uniform on the unit sphere, theta ~ N(0, --rot-deg);
  - translation: t_est = t_gt + e, e_x, e_y, e_z ~ N(0, --trans-mm) each (mm), and the depth
    component additionally scaled: e_z ~ N(0, --depth-factor * --trans-mm) (monocular methods err
    most along the viewing ray);
  - score = 1 / (1 + |theta| / rot_deg + |e| / trans_mm), so better estimates score higher;
  - time = -1 (unknown).
Usage:
  perturb_bop_poses.py DATASET --split train_pbr -o preds.csv [--rot-deg 3] [--trans-mm 5] [--seed 0]
"""
import argparse
import json
import math
import os
import random


def rotation(axis, angle):
    x, y, z = axis
    c, s, k = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return [[c + x * x * k, x * y * k - z * s, x * z * k + y * s],
            [y * x * k + z * s, c + y * y * k, y * z * k - x * s],
            [z * x * k - y * s, z * y * k + x * s, c + z * z * k]]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dataset")
    p.add_argument("--split", default="test")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--rot-deg", type=float, default=3.0)
    p.add_argument("--trans-mm", type=float, default=5.0)
    p.add_argument("--depth-factor", type=float, default=2.0)
    p.add_argument("--drop", type=float, default=0.05)
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args()
    if a.rot_deg <= 0 or a.trans_mm <= 0 or not 0 <= a.drop <= 1:
        p.error("--rot-deg and --trans-mm must be > 0, --drop in [0, 1]")
    rng = random.Random(a.seed)
    split_dir = os.path.join(a.dataset, a.split)
    lines = ["scene_id,im_id,obj_id,score,R,t,time"]
    for scene in sorted(d for d in os.listdir(split_dir) if d.isdigit()):
        with open(os.path.join(split_dir, scene, "scene_gt.json")) as f:
            gt = json.load(f)
        for im_id in sorted(gt, key=int):
            for g in gt[im_id]:
                if rng.random() < a.drop:
                    continue
                axis = [rng.gauss(0, 1) for _ in range(3)]
                n = math.sqrt(sum(v * v for v in axis)) or 1.0
                theta = math.radians(rng.gauss(0, a.rot_deg))
                r_gt = [g["cam_R_m2c"][3 * i:3 * i + 3] for i in range(3)]
                r = matmul(rotation([v / n for v in axis], theta), r_gt)
                e = [rng.gauss(0, a.trans_mm), rng.gauss(0, a.trans_mm), rng.gauss(0, a.depth_factor * a.trans_mm)]
                t = [g["cam_t_m2c"][i] + e[i] for i in range(3)]
                score = 1.0 / (1.0 + abs(math.degrees(theta)) / a.rot_deg + math.sqrt(sum(v * v for v in e)) / a.trans_mm)
                lines.append("{},{},{},{!r},{},{},-1".format(
                    int(scene), int(im_id), g["obj_id"], score,
                    " ".join(repr(v) for row in r for v in row), " ".join(repr(v) for v in t)))
    with open(a.output + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(a.output + ".tmp", a.output)
    print("wrote {} ({} estimates)".format(a.output, len(lines) - 1))


if __name__ == "__main__":
    main()
