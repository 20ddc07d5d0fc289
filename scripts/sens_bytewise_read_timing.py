#!/usr/bin/env python3
"""Times reading a ScanNet .sens the way the Python reference exporters do (VoteNet / mmdet3d's
extract_posed_images.py read every frame's colour and depth payload with struct.unpack('c' * n),
one byte at a time, whatever frames they keep). Reading only: no decoding, nothing written.
For comparison with `gtforge bench scannet`, e.g.
  gtforge bench scannet --frames 40 --repeats 1 --keep-scan out/bench_scans
  /usr/bin/python3 scripts/sens_bytewise_read_timing.py out/bench_scans/scene0000_00/scene0000_00.sens
"""
import struct
import sys
import time

with open(sys.argv[1], 'rb') as f:
    assert struct.unpack('<I', f.read(4))[0] == 4, 'not a .sens v4 file'
    name_bytes = struct.unpack('<Q', f.read(8))[0]
    f.read(name_bytes + 4 * 64 + 2 * 4 + 4 * 4 + 4)  # name, matrices, compressions, sizes, depthShift
    frames = struct.unpack('<Q', f.read(8))[0]
    start = time.time()
    for _ in range(frames):
        f.read(64 + 16)  # camera_to_world, timestamps
        color_bytes, depth_bytes = struct.unpack('<QQ', f.read(16))
        color = b''.join(struct.unpack('c' * color_bytes, f.read(color_bytes)))
        depth = b''.join(struct.unpack('c' * depth_bytes, f.read(depth_bytes)))
    seconds = time.time() - start
print('%d frames read byte by byte: %.3f s, %.1f ms per frame' % (frames, seconds, seconds / max(frames, 1) * 1e3))
