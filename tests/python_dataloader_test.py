#!/usr/bin/python3
"""The Python module `gtforge` as a torch Dataset: a DataLoader with 2 worker processes iterates
ImVoxelDataset samples of the committed synthetic scan (samples/scannet/scene0001_00 through
`gtforge scannet images` and `scannet export --layout mmdet3d`), and what the workers return
equals what the main process gets for the same (index, epoch): numpy arrays of the documented
dtypes and shapes, deterministic from the seed. Also the sampler functions against their contract.

Usage: python_dataloader_test.py GTFORGE_BINARY MODULE_DIR SOURCE_DIR
"""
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


class ScanNetViews(torch.utils.data.Dataset):
    """What a training script writes: gtforge does the work, torch collates."""

    def __init__(self, **kwargs):
        self.data = gtforge.ImVoxelDataset(**kwargs)
        self.epoch = 0

    def __len__(self):
        return len(self.data)

    def __getitem__(self, index):
        sample = self.data.get(index, self.epoch)
        return {k: v for k, v in sample.items() if isinstance(v, np.ndarray) and k not in ('boxes', 'labels')}


def run(*args):
    subprocess.run([gtforge_binary, *args, '-q'], check=True)


with tempfile.TemporaryDirectory() as tmp:
    scan = os.path.join(source_dir, 'samples', 'scannet', 'scene0001_00')
    run('scannet', 'images', scan, '-o', os.path.join(tmp, 'posed'), '--frames', '0')
    run('scannet', 'export', scan, '-o', os.path.join(tmp, 'boxes'), '--layout', 'mmdet3d')
    kwargs = dict(images=os.path.join(tmp, 'posed'), boxes=os.path.join(tmp, 'boxes'), views=3, rays=64,
                  n_voxels=(20, 20, 8), voxel_size=(0.32, 0.32, 0.32), seed=5)
    ds = ScanNetViews(**kwargs)
    assert len(ds) == 1 and ds.data.scenes == ['scene0001_00']

    direct = ds.data.get(0, 0)
    assert direct['scene'] == 'scene0001_00'
    expect = {'images': (np.uint8, (3, 480, 640, 3)), 'projection': (np.float32, (3, 3, 4)),
              'points': (np.float32, (3, 20, 20, 8)), 'pixel': (np.int32, (3, 20, 20, 8)),
              'valid_count': (np.int32, (20, 20, 8)), 'ray_voxel': (np.int32, (64, 2)),
              'ray_xyz': (np.float32, (64, 2, 3)), 'labels': (np.int32, (direct['labels'].shape[0],))}
    for name, (dtype, shape) in expect.items():
        a = direct[name]
        assert a.dtype == dtype and a.shape == shape, (name, a.dtype, a.shape)
    assert direct['images'].flags['OWNDATA'] is False, 'the array views the C++ buffer (no copy)'
    assert (direct['valid_count'] == (direct['pixel'] >= 0).sum(axis=0)).all()
    np.testing.assert_array_equal(direct['points'], gtforge.grid_points((20, 20, 8), (0.32,) * 3, (0, 0, 0.5)))

    # Four passes over one sample per epoch with 2 workers: each worker's sample equals the main
    # process's for that epoch.
    class Epochs(torch.utils.data.Dataset):
        def __len__(self):
            return 4

        def __getitem__(self, epoch):
            ds.epoch = epoch
            return ds[0]

    loader = torch.utils.data.DataLoader(Epochs(), batch_size=2, num_workers=2)
    seen = 0
    for batch_index, batch in enumerate(loader):
        assert batch['pixel'].shape == (2, 3, 20, 20, 8), batch['pixel'].shape
        assert batch['images'].dtype == torch.uint8
        for j in range(2):
            want = ds.data.get(0, 2 * batch_index + j)
            for name in ('pixel', 'view_ids', 'ray_voxel', 'images'):
                np.testing.assert_array_equal(batch[name][j].numpy(), want[name], err_msg=name)
            seen += 1
    assert seen == 4

    # The sampler: shards of any count partition the epoch's order.
    order = gtforge.epoch_order(11, 3, 1)
    assert sorted(order.tolist()) == list(range(11))
    for shards in range(1, 8):
        parts = [gtforge.shard_of_epoch(11, 1, 3, s, shards) for s in range(shards)]
        assert sorted(np.concatenate(parts).tolist()) == list(range(11)), shards
        np.testing.assert_array_equal(parts[0], order[::shards])
    views = gtforge.draw_views(10, 4, 1, 2, 3)
    assert len(set(views.tolist())) == 4
    pixel, count = gtforge.backproject(direct['points'], direct['projection'], 160, 120)
    np.testing.assert_array_equal(pixel.reshape(direct['pixel'].shape), direct['pixel'])
    np.testing.assert_array_equal(count.reshape(direct['valid_count'].shape), direct['valid_count'])
print('python module + torch DataLoader (2 workers): ok')
