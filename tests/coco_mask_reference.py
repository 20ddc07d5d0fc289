"""Independent reference for tests/eval_mask_test.cc: pycocotools' COCOeval (segm, iscrowd 0,
its area ranges, default parameters) and clean-pvnet's AP70, written again from their definitions
in numpy, with its own COCO compressed-RLE decoder. No gtforge code is used.

usage: coco_mask_reference.py IN.json RESULTS.json OUT.json
IN.json: {"height", "width", "categories": [...], "images": [{"scene_id", "im_id", "target": bool,
          "gts": [{"obj_id", "visib_fract", "mask": row-major 0/1 list}], "inst_count": {obj: n}}],
          "area_ranges": optional [[lo, hi], ...], default pycocotools' all, small, medium, large}
RESULTS.json: the BOP/COCO segmentation results list given to gtforge.
"""
import json
import sys

import numpy as np


def decode_rle_string(s, h, w):
    counts = []
    p = 0
    while p < len(s):
        x = 0
        k = 0
        more = True
        while more:
            c = ord(s[p]) - 48
            x |= (c & 0x1F) << (5 * k)
            more = bool(c & 0x20)
            p += 1
            k += 1
            if not more and (c & 0x10):
                x |= -1 << (5 * k)
        if len(counts) > 2:
            x += counts[-2]
        counts.append(x)
    return rle_counts_to_mask(counts, h, w)


def rle_counts_to_mask(counts, h, w):
    flat = np.zeros(h * w, dtype=bool)
    pos = 0
    for i, c in enumerate(counts):
        if i % 2 == 1:
            flat[pos:pos + c] = True
        pos += c
    assert pos == h * w
    return flat.reshape((h, w), order="F")


def iou(d, g):
    inter = np.logical_and(d, g).sum()
    union = np.logical_or(d, g).sum()
    return float(inter) / float(union) if union > 0 else 0.0


def main():
    inp = json.load(open(sys.argv[1]))
    results = json.load(open(sys.argv[2]))
    h, w = inp["height"], inp["width"]
    cats = sorted(inp["categories"])
    images = [im for im in inp["images"] if im["target"]]
    key = {(im["scene_id"], im["im_id"]): n for n, im in enumerate(images)}
    gts = {}  # (img, cat) -> list of masks
    for n, im in enumerate(images):
        for g in im["gts"]:
            m = np.array(g["mask"], dtype=bool).reshape(h, w)
            if m.sum() >= 1:
                gts.setdefault((n, g["obj_id"]), []).append(m)
    dts = {}  # (img, cat) -> list of (score, mask), file order
    for r in results:
        k = (r["scene_id"], r["image_id"])
        if k not in key:
            continue
        seg = r["segmentation"]
        sh, sw = seg["size"]
        m = decode_rle_string(seg["counts"], sh, sw) if isinstance(seg["counts"], str) else rle_counts_to_mask(seg["counts"], sh, sw)
        dts.setdefault((key[k], r["category_id"]), []).append((r["score"], m))

    iou_thrs = np.linspace(.5, 0.95, int(np.round((0.95 - .5) / .05)) + 1, endpoint=True)
    rec_thrs = np.linspace(.0, 1.00, int(np.round((1.00 - .0) / .01)) + 1, endpoint=True)
    max_dets = [1, 10, 100]
    T, R, K, M = len(iou_thrs), len(rec_thrs), len(cats), len(max_dets)

    area_rngs = inp.get("area_ranges", [[0 ** 2, 1e5 ** 2], [0 ** 2, 32 ** 2], [32 ** 2, 96 ** 2], [96 ** 2, 1e5 ** 2]])
    A = len(area_rngs)

    def evaluate_img(n, c, rng):
        g = gts.get((n, c), [])
        d = dts.get((n, c), [])
        if not g and not d:
            return None
        g_ig = np.array([m.sum() < rng[0] or m.sum() > rng[1] for m in g], dtype=bool)
        gtind = np.argsort(g_ig, kind="mergesort")
        g = [g[i] for i in gtind]
        g_ig = g_ig[gtind]
        order = np.argsort([-s for s, _ in d], kind="mergesort")
        d = [d[i] for i in order[:max_dets[-1]]]
        ious = np.array([[iou(dm, gm) for gm in g] for _, dm in d]).reshape(len(d), len(g))
        dtm = np.zeros((T, len(d)))
        gtm = np.zeros((T, len(g)))
        dt_ig = np.zeros((T, len(d)), dtype=bool)
        if len(g) and len(d):
            for ti, t in enumerate(iou_thrs):
                for di in range(len(d)):
                    best = min([t, 1 - 1e-10])
                    m = -1
                    for gi in range(len(g)):
                        if gtm[ti, gi] > 0:
                            continue
                        if m > -1 and not g_ig[m] and g_ig[gi]:
                            break
                        if ious[di, gi] < best:
                            continue
                        best = ious[di, gi]
                        m = gi
                    if m == -1:
                        continue
                    dt_ig[ti, di] = g_ig[m]
                    dtm[ti, di] = m + 1
                    gtm[ti, m] = di + 1
        out_of_range = np.array([dm.sum() < rng[0] or dm.sum() > rng[1] for _, dm in d], dtype=bool).reshape(1, len(d))
        dt_ig = np.logical_or(dt_ig, np.logical_and(dtm == 0, np.repeat(out_of_range, T, 0)))
        return {"scores": [s for s, _ in d], "dtm": dtm, "dt_ig": dt_ig, "ngt": int(np.sum(~g_ig))}

    evals = {(n, c, a): evaluate_img(n, c, area_rngs[a]) for c in cats for a in range(A) for n in range(len(images))}
    precision = -np.ones((T, R, K, A, M))
    recall = -np.ones((T, K, A, M))
    for ki, c in enumerate(cats):
        for a in range(A):
            for mi, md in enumerate(max_dets):
                E = [evals[(n, c, a)] for n in range(len(images)) if evals[(n, c, a)] is not None]
                if not E:
                    continue
                scores = np.concatenate([np.array(e["scores"][:md], dtype=float) for e in E])
                inds = np.argsort(-scores, kind="mergesort")
                dtm = np.concatenate([e["dtm"][:, :md] for e in E], axis=1)[:, inds]
                dt_ig = np.concatenate([e["dt_ig"][:, :md] for e in E], axis=1)[:, inds]
                npig = sum(e["ngt"] for e in E)
                if npig == 0:
                    continue
                tps = np.logical_and(dtm > 0, np.logical_not(dt_ig))
                fps = np.logical_and(np.logical_not(dtm > 0), np.logical_not(dt_ig))
                tp_sum = np.cumsum(tps, axis=1).astype(float)
                fp_sum = np.cumsum(fps, axis=1).astype(float)
                for t in range(T):
                    tp, fp = tp_sum[t], fp_sum[t]
                    nd = len(tp)
                    rc = tp / npig
                    pr = tp / (fp + tp + np.spacing(1))
                    recall[t, ki, a, mi] = rc[-1] if nd else 0
                    pr = pr.tolist()
                    for i in range(nd - 1, 0, -1):
                        if pr[i] > pr[i - 1]:
                            pr[i - 1] = pr[i]
                    q = np.zeros(R)
                    for ri, pi in enumerate(np.searchsorted(rc, rec_thrs, side="left")):
                        if pi >= nd:
                            break
                        q[ri] = pr[pi]
                    precision[t, :, ki, a, mi] = q

    def mean_valid(s):
        s = s[s > -1]
        return float(np.mean(s)) if s.size else -1.0

    out = {
        "AP": mean_valid(precision[:, :, :, 0, 2]),
        "AP50": mean_valid(precision[np.where(iou_thrs == 0.5)[0]][:, :, :, 0, 2]),
        "AP75": mean_valid(precision[np.where(iou_thrs == 0.75)[0]][:, :, :, 0, 2]),
        "AR1": mean_valid(recall[:, :, 0, 0]),
        "AR10": mean_valid(recall[:, :, 0, 1]),
        "AR100": mean_valid(recall[:, :, 0, 2]),
        "AP_area": [mean_valid(precision[:, :, :, a, 2]) for a in range(A)],
        "AR_area": [mean_valid(recall[:, :, a, 2]) for a in range(A)],
        "category_ap": {str(c): mean_valid(precision[:, :, ki, 0, 2]) for ki, c in enumerate(cats)},
    }

    # Per target instance: bop19 valid GTs, detections assigned greedily by score (stable) to the
    # unassigned GT of their object with the highest IoU > 0 (first GT on ties).
    ious_all = []
    for n, im in enumerate(images):
        valid = [False] * len(im["gts"])
        left = {int(k): v for k, v in im["inst_count"].items()}
        for gi in sorted(range(len(im["gts"])), key=lambda i: -im["gts"][i]["visib_fract"]):
            o = im["gts"][gi]["obj_id"]
            if left.get(o, 0) > 0:
                valid[gi] = True
                left[o] -= 1
        masks = [np.array(g["mask"], dtype=bool).reshape(h, w) for g in im["gts"]]
        assigned = [None] * len(masks)
        for c in set(g["obj_id"] for g in im["gts"]):
            d = dts.get((n, c), [])
            for di in sorted(range(len(d)), key=lambda i: -d[i][0]):
                best, bi = 0.0, -1
                for gi, g in enumerate(im["gts"]):
                    if g["obj_id"] != c or assigned[gi] is not None:
                        continue
                    v = iou(d[di][1], masks[gi])
                    if v > best:
                        best, bi = v, gi
                if bi >= 0:
                    assigned[bi] = d[di][1]
        for gi in range(len(masks)):
            if valid[gi]:
                ious_all.append(iou(assigned[gi], masks[gi]) if assigned[gi] is not None else 0.0)
    v = np.array(ious_all)
    out["instances"] = len(v)
    out["mean_iou"] = float(np.mean(v))
    out["median_iou"] = float(np.quantile(v, 0.5))
    out["q25_iou"] = float(np.quantile(v, 0.25))
    out["q90_iou"] = float(np.quantile(v, 0.9))
    out["ap70"] = float(np.mean(v > 0.7))
    json.dump(out, open(sys.argv[3], "w"))


main()
