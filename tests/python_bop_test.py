#!/usr/bin/python3
"""gtforge.BopDataset (pose and fruxel samples of a BOP dataset) under a torch DataLoader with 2
worker processes, on a small dataset rendered here (`gtforge render` of a 128x96 spec, then
`gtforge keypoints` and `gtforge fruxel`). Checked independently in numpy: the crop K and pose
project the model points into the crop's full masks; the fruxel volume's frontmost occupied
slice is the front_depth array; what the workers return equals the main process's arrays
and the npy files `gtforge sample` writes for the same seed.

Usage: python_bop_test.py GTFORGE_BINARY MODULE_DIR SOURCE_DIR
"""
import json
import os
import subprocess
import sys
import tempfile

gtforge_binary, module_dir, source_dir = sys.argv[1:4]
sys.path.insert(0, module_dir)

import numpy as np  # noqa: E402
import torch  # noqa: E402
import torch.utils.data  # noqa: E402

import gtforge  # noqa: E402


class Frames(torch.utils.data.Dataset):
    def __init__(self, **kwargs):
        self.data, self.epoch = gtforge.BopDataset(**kwargs), 0

    def __len__(self):
        return len(self.data)

    def __getitem__(self, index):
        return {k: v for k, v in self.data.get(index, self.epoch).items() if isinstance(v, np.ndarray)}


def run(*args, quiet=True):
    subprocess.run([gtforge_binary, *args] + (['-q'] if quiet else []), check=True, stdout=subprocess.DEVNULL)


models = os.path.abspath(os.path.join(source_dir, 'samples', 'models'))
spec = {"seed": 3, "scenes": 1, "frames_per_scene": 3,
        "camera": {"K": [150, 0, 63.5, 0, 150, 47.5, 0, 0, 1], "width": 128, "height": 96},
        "models": [{"obj_id": 1, "path": models + "/torus.ply"}, {"obj_id": 2, "path": models + "/box.obj"},
                   {"obj_id": 3, "path": models + "/sphere.ply"}],
        "placement": {"count": 3, "area": [0.45, 0.45]},
        "cameras": {"type": "hemisphere", "distance": [0.5, 0.6], "elevation_deg": [40, 60]},
        "lights": [{"position": [0.4, -0.3, 1.5], "intensity": 0.8}]}

with tempfile.TemporaryDirectory() as tmp:
    with open(os.path.join(tmp, 'spec.json'), 'w') as f:
        json.dump(spec, f)
    data = os.path.join(tmp, 'bop')
    run('render', os.path.join(tmp, 'spec.json'), '-o', data, '-j', '2')
    run('keypoints', data, quiet=False)
    run('fruxel', data, '--near', '0.2', '--far', '1.0', '--slices', '64', '--downsample', '2', '--z-test', 'midpoint')

    kwargs = dict(root=data, encoder='pose', crop_size=64, points=200, full_masks=True, depth=True, flip=0.5,
                  scale=(0.9, 1.1), jitter=(0.2, 0.2, 0.2), seed=9)
    ds = Frames(**kwargs)
    assert len(ds) == 3 and ds.data.frames[0] == ('train_pbr', 0, 0), ds.data.frames
    hits = total = 0
    for epoch in range(2):
        for i in range(3):
            s = ds.data.get(i, epoch)
            n = s['obj_id'].shape[0]
            assert s['rgb'].shape == (n, 64, 64, 3) and s['rgb'].dtype == np.uint8
            assert s['K'].shape == (n, 3, 3) and s['pose'].dtype == np.float32
            assert s['keypoints_3d'].shape == (n, 9, 3), s['keypoints_3d'].shape
            assert s['depth'].shape == (n, 64, 64) and s['depth'].dtype == np.float32
            assert (s['depth'][s['mask_visib'] == 1] > 0).all()  # the rendered objects have depth
            for k in range(n):  # numpy: project the model points into the crop's full mask
                cam = s['model_points'][k] @ s['pose'][k][:, :3].T + s['pose'][k][:, 3]
                uv = cam @ s['K'][k].T
                u, v = np.rint(uv[:, 0] / uv[:, 2]).astype(int), np.rint(uv[:, 1] / uv[:, 2]).astype(int)
                ok = (u >= 0) & (v >= 0) & (u < 64) & (v < 64)
                fuv = cam @ s['frame_K'].T  # only points inside the frame: the mask ends at its border
                fu, fv = fuv[:, 0] / fuv[:, 2], fuv[:, 1] / fuv[:, 2]
                h, w = s['image_size']
                ok &= (fu >= 0.5) & (fv >= 0.5) & (fu <= w - 1.5) & (fv <= h - 1.5)
                # The mask grown by one frame pixel (vertices on the silhouette's edge; the crop
                # scales a frame pixel by s = crop_from_image[0, 0]).
                r = max(1, int(np.ceil(s['crop_from_image'][k][0, 0])))
                m = np.pad(s['mask'][k], r)
                grown = np.max([m[r + dy:r + 64 + dy, r + dx:r + 64 + dx]
                                for dy in range(-r, r + 1) for dx in range(-r, r + 1)], axis=0)
                hits += int(grown[v[ok], u[ok]].sum())
                total += int(ok.sum())
    assert total > 500 and hits / total > 0.995, (hits, total)

    loader = torch.utils.data.DataLoader(ds, batch_size=None, num_workers=2)
    for i, batch in enumerate(loader):
        direct = ds.data.get(i, 0)
        for name, value in batch.items():
            assert np.array_equal(value.numpy(), direct[name]), name

    # The npy files of `gtforge sample` for the same seed and options are the same arrays.
    out = os.path.join(tmp, 'samples')
    run('sample', data, '--encoder', 'pose', '--crop-size', '64', '--points', '200', '--full-masks', '--depth', '--flip', '0.5',
        '--scale', '0.9,1.1', '--jitter', '0.2,0.2,0.2', '--seed', '9', '--index', '1', '-o', out)
    direct = ds.data.get(1, 0)
    for name in ('rgb', 'mask', 'depth', 'K', 'pose', 'model_points'):
        assert np.array_equal(np.load(os.path.join(out, '000000', name + '.npy')), direct[name]), name

    fr = gtforge.BopDataset(data, encoder='fruxel', flip=0.5, seed=2)
    for i in range(3):
        s = fr.get(i, 1)
        assert s['image'].shape == (96, 128, 3) and s['fruxel'].shape == (48, 64, 64) and s['fruxel'].dtype == np.uint8
        zn, zf, sz = s['fruxel_range']
        occupied = s['fruxel'].any(axis=2)
        first = np.argmax(s['fruxel'], axis=2)
        front = np.where(occupied, zn + (first + 0.5) * sz, 0)
        assert np.allclose(front, s['front_depth'], atol=1e-5)
        assert occupied.sum() > 50
    try:
        gtforge.BopDataset(data, encoder='fruxel', scale=(1, 2))
        raise AssertionError('a zoom of fruxel targets was accepted')
    except ValueError as e:
        assert 'fruxel' in str(e)
print('python_bop ok')
