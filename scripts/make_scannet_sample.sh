#!/bin/sh
# Regenerates samples/scannet/scene0001_00, the synthetic ScanNet scan that gtforge's own
# `render --layout scannet` writes from samples/scannet_scene.json (tests check that this command
# reproduces the committed files byte for byte). Usage: scripts/make_scannet_sample.sh [BUILD_DIR]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
gtforge=${1:-$root/build}/tools/gtforge
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$gtforge" render "$root/samples/scannet_scene.json" -o "$tmp/out" --layout scannet --first-scene 1 -q
rm -rf "$root/samples/scannet/scene0001_00"
cp -r "$tmp/out/scans/scene0001_00" "$root/samples/scannet/scene0001_00"
echo "wrote $root/samples/scannet/scene0001_00"
