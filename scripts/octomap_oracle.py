#!/usr/bin/env python3
"""Writes tests/data/octomap/geb079_oracle.json from octomap-python (OctoMap's own reader).

The fixture holds what OctoMap itself says about shared/maps/octomap/geb079.bt: its
resolution, metric bounding box, node and leaf counts, the occupied and free voxel counts
per x, y and z layer of the voxel grid over that box, and the state of 4000 sampled voxels
(occupied, free, or unknown = no node) found with OcTree.search. The Rust test
(tests/integration/map_formats.rs) checks chi's own .bt decoder against it.

    pip install octomap-python numpy
    python3 scripts/octomap_oracle.py [path/to/geb079.bt] [out.json]
"""

import json
import sys

import numpy as np
import octomap

src = sys.argv[1] if len(sys.argv) > 1 else "../shared/maps/octomap/geb079.bt"
out = sys.argv[2] if len(sys.argv) > 2 else "tests/data/octomap/geb079_oracle.json"

tree = octomap.OcTree(0.1)
assert tree.readBinary(src.encode()), f"octomap could not read {src}"
res = tree.getResolution()
lo = np.array(tree.getMetricMin())
hi = np.array(tree.getMetricMax())
key_lo = np.rint(lo / res).astype(np.int64)
dims = np.rint((hi - lo) / res).astype(np.int64)

# Every leaf, expanded into its voxels, as per-layer counts (a pruned leaf of size s covers
# (s/res)^3 voxels).
occ_layers = [np.zeros(d, dtype=np.int64) for d in dims]
free_layers = [np.zeros(d, dtype=np.int64) for d in dims]
occupied_leaf_voxels = []
for leaf in tree.begin_leafs():
    size = leaf.getSize()
    n = int(round(size / res))
    corner = np.array(leaf.getCoordinate()) - size / 2
    first = np.rint(corner / res).astype(np.int64) - key_lo
    layers = occ_layers if tree.isNodeOccupied(leaf) else free_layers
    for k in range(3):
        layers[k][first[k] : first[k] + n] += n * n
    if tree.isNodeOccupied(leaf) and n == 1:
        occupied_leaf_voxels.append(first.tolist())

rng = np.random.default_rng(20261215)
samples = [rng.integers(0, dims).tolist() for _ in range(3000)]
samples += [occupied_leaf_voxels[i] for i in rng.choice(len(occupied_leaf_voxels), 1000)]
states = []
for v in samples:
    centre = (np.array(v) + key_lo + 0.5) * res
    node = tree.search(centre)
    try:
        states.append("occupied" if tree.isNodeOccupied(node) else "free")
    except octomap.NullPointerException:  # search found no node: unknown space
        states.append("unknown")

fixture = {
    "source": "octomap-python " + getattr(octomap, "__version__", "?") + " reading " + src,
    "resolution": res,
    "metric_min": lo.tolist(),
    "metric_max": hi.tolist(),
    "dims": dims.tolist(),
    "nodes": tree.size(),
    "leaves": tree.getNumLeafNodes(),
    "occupied_per_layer": [l.tolist() for l in occ_layers],
    "free_per_layer": [l.tolist() for l in free_layers],
    "samples": [v + [s] for v, s in zip(samples, states)],
}
with open(out, "w", encoding="utf-8") as f:
    json.dump(fixture, f, separators=(",", ":"))
print(f"wrote {out}: dims {dims.tolist()}, {sum(occ_layers[0])} occupied, {sum(free_layers[0])} free voxels")
