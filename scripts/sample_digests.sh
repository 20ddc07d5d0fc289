#!/usr/bin/env bash
# Renders the sample specs in every layout gtforge writes (BOP with fruxels, SIXD 2017, ScanNet
# scans, a Z-GAN folder) and prints "sha256  path" for every file, sorted, so two builds can be
# compared byte for byte (tests/sample_digests_test.cc keeps the expected list in
# tests/data/sample_digests.txt; regenerate it with: scripts/sample_digests.sh build/tools/gtforge
# > tests/data/sample_digests.txt, and say why in the commit).
# Usage: scripts/sample_digests.sh GTFORGE_BINARY
set -euo pipefail
bin=$(realpath "$1")
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$bin" render "$root/samples/scene.json" -o bop -q -j 2 --fruxel --fruxel-slices 16 --fruxel-downsample 8 \
  --fruxel-zgan zgan >/dev/null
"$bin" render "$root/samples/scene.json" -o sixd --layout sixd -q -j 2 >/dev/null
"$bin" render "$root/samples/scannet_scene.json" -o scannet --layout scannet --first-scene 1 -q -j 2 >/dev/null
find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum
