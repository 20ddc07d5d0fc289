#!/usr/bin/python3
"""The Python module's keypoint functions (issue 17): keypoint_targets against a direct numpy
computation, vote_keypoints recovering the keypoints from exact dense maps, bad shapes raising.

Usage: python_keypoints_test.py MODULE_DIR
"""
import sys

sys.path.insert(0, sys.argv[1])
import numpy as np  # noqa: E402

import gtforge  # noqa: E402

K = np.array([[500.0, 0, 159.5], [0, 480.0, 119.5], [0, 0, 1]])
a = 0.7
R = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1.0]])
t = np.array([0.01, -0.02, 0.6])
kp3 = np.array([[0.03, 0.01, -0.02], [-0.04, 0.02, 0.01], [0.0, -0.05, 0.03], [0.05, 0.04, 0.0], [0, 0, 0]])
H, W = 240, 320
yy, xx = np.mgrid[0:H, 0:W]
mask = (((xx - 170) / 45.0) ** 2 + ((yy - 110) / 35.0) ** 2 < 1).astype(np.uint8)

t_ = gtforge.keypoint_targets(K, R, t, kp3, mask)
proj = (K @ (R @ kp3.T + t[:, None])).T
kp2 = proj[:, :2] / proj[:, 2:]
assert np.abs(t_["keypoints_2d"] - kp2).max() < 1e-9
ys, xs = np.nonzero(mask)  # row-major, as the module lists pixels
assert np.array_equal(t_["pixels"], np.stack([xs, ys], 1).astype(np.float32))
d = kp2[None, :, :] - np.stack([xs, ys], 1)[:, None, :]
dist = np.linalg.norm(d, axis=2)
assert np.abs(t_["distances"] - dist).max() < 1e-3
assert np.abs(t_["vectors"] - d / dist[:, :, None]).max() < 1e-5

# Dense maps as a network outputs them: (H, W, 1 + N) and (H, W, 1 + 2N).
n = len(kp3)
dense_d = np.zeros((H, W, 1 + n), np.float32)
dense_d[..., 0] = mask
dense_d[ys, xs, 1:] = t_["distances"]
dense_v = np.zeros((H, W, 1 + 2 * n), np.float32)
dense_v[..., 0] = mask
dense_v[ys, xs, 1:] = t_["vectors"].reshape(len(ys), 2 * n)
for decoder, dense in (("distance", dense_d), ("vector", dense_v)):
    r = gtforge.vote_keypoints(dense, decoder=decoder, seed=3)
    err = np.linalg.norm(r["points"] - kp2, axis=1)
    assert err.max() < 0.5, (decoder, err)
    assert r["covariances"].shape == (n, 2, 2) and r["confidence"].shape == (n,)
    assert (r["confidence"] > 0.9).all(), r["confidence"]
    print(decoder, "voting: max keypoint error %.4f px" % err.max())

for bad in (dense_d[..., :4], dense_d[0]):  # 4 channels is no 1 + 2N; 2-D is no map
    try:
        gtforge.vote_keypoints(bad, decoder="vector" if bad.ndim == 3 else "distance")
    except ValueError as e:
        print("refused:", e)
    else:
        raise AssertionError("bad maps accepted")
print("ok")
