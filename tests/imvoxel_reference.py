#!/usr/bin/python3
"""Independent numpy port of ImVoxelNet's geometry (saic-vul/imvoxelnet), for the tests.

  get_points / backproject     mmdet3d/models/detectors/imvoxelnet.py (torch -> numpy, float32)
  get_data_info extrinsic      mmdet3d/datasets/scannet_monocular_dataset.py
  _compute_projection          mmdet3d/models/detectors/imvoxelnet.py
  rescale_size                 mmcv.image.geometric (Resize keep_ratio)

Usage:
  imvoxel_reference.py backproject IN.json OUT_DIR   -> points.npy (3,Nx,Ny,Nz) f4, pixel.npy (V,N) i4
  imvoxel_reference.py projection IN.json OUT_DIR    -> extrinsic.npy (V,4,4) f4, projection.npy (V,3,4) f4,
                                                        img_shape.npy (2,) i4
"""
import json
import os
import sys

import numpy as np


def get_points(n_voxels, voxel_size, origin):
    # torch: stack(meshgrid(arange(nx), arange(ny), arange(nz)))  ('ij' indexing)
    n = np.asarray(n_voxels, dtype=np.int64)
    s = np.asarray(voxel_size, dtype=np.float32)
    o = np.asarray(origin, dtype=np.float32)
    idx = np.stack(np.meshgrid(np.arange(n[0]), np.arange(n[1]), np.arange(n[2]), indexing='ij'))
    # n_voxels / 2. is a float32 tensor in torch (the default dtype)
    new_origin = (o - (n / 2.).astype(np.float32) * s).astype(np.float32)
    return (idx.astype(np.float32) * s.reshape(3, 1, 1, 1) + new_origin.reshape(3, 1, 1, 1)).astype(np.float32)


def backproject(points, projection, width, height):
    """The index part of backproject: for every view and voxel the feature pixel y * W + x, or -1."""
    n_images = projection.shape[0]
    pts = points.reshape(3, -1)
    pts = np.concatenate([pts, np.ones_like(pts[:1])], axis=0).astype(np.float32)
    # torch.bmm(projection, points) in float32; summed in column order (which torch's CPU bmm matched)
    p = projection.astype(np.float32)
    acc = p[:, :, 0:1] * pts[None, 0:1]
    for c in range(1, 4):
        acc = (acc + p[:, :, c:c + 1] * pts[None, c:c + 1]).astype(np.float32)
    x = np.round(acc[:, 0] / acc[:, 2])   # half to even, as torch.round
    y = np.round(acc[:, 1] / acc[:, 2])
    z = acc[:, 2]
    with np.errstate(invalid='ignore'):
        valid = (x >= 0) & (y >= 0) & (x < width) & (y < height) & (z > 0)
    pixel = np.full((n_images, pts.shape[1]), -1, dtype=np.int32)
    pixel[valid] = (y[valid].astype(np.int64) * width + x[valid].astype(np.int64)).astype(np.int32)
    return pixel


def rescale_size(w, h, scale):
    max_long_edge, max_short_edge = max(scale), min(scale)
    scale_factor = min(max_long_edge / max(h, w), max_short_edge / min(h, w))
    return int(w * float(scale_factor) + 0.5), int(h * float(scale_factor) + 0.5)


def main():
    mode, cfg_path, out = sys.argv[1], sys.argv[2], sys.argv[3]
    cfg = json.load(open(cfg_path))
    if mode == 'backproject':
        points = get_points(cfg['n'], cfg['s'], cfg['o'])
        projection = np.asarray(cfg['projections'], dtype=np.float32).reshape(-1, 3, 4)
        np.save(os.path.join(out, 'points.npy'), points)
        np.save(os.path.join(out, 'pixel.npy'), backproject(points, projection, cfg['width'], cfg['height']))
    elif mode == 'projection':
        # ScanNetMultiViewDataset.get_data_info, from the files a ScanNet posed-image layout holds
        axis_align = np.load(cfg['axis_align_npy']).astype(np.float32)
        extrinsics = [np.linalg.inv(axis_align @ np.loadtxt(f)).astype(np.float32) for f in cfg['poses']]
        intrinsic = np.loadtxt(cfg['intrinsic_txt']).astype(np.float32)
        w, h = rescale_size(cfg['ori_width'], cfg['ori_height'], (640, 480))
        stride = 4
        k = intrinsic[:3, :3].copy()
        ratio = cfg['ori_height'] / (h / stride)
        k[:2] /= ratio
        projection = np.stack([k @ e[:3] for e in extrinsics]).astype(np.float32)
        np.save(os.path.join(out, 'extrinsic.npy'), np.stack(extrinsics))
        np.save(os.path.join(out, 'projection.npy'), projection)
        np.save(os.path.join(out, 'img_shape.npy'), np.array([h, w], dtype=np.int32))
    else:
        sys.exit('unknown mode ' + mode)


if __name__ == '__main__':
    main()
