#!/usr/bin/env python3
"""A synthetic Warframe-style voxel map (.3dmap) and a scenario file (.3dscen) for it.

The shipped Warframe maps are two; the issue's "Complex" (246 x 154 x 205, 46 k blocked) and
the larger ones (60-240 M cells) are not shipped. This writes maps of their shape to measure
the planner on: a box of mostly free space holding hollow rooms one voxel thick, each with a
few doorways (a shell with d doorways has d - 1 handles, so each adds holes), some touching
their neighbours, pillars from floor to ceiling of a room, and floating slabs.

The scenario's `optimal` column is 0 (unknown): `chi-plan bench --scenario` prints the
A* cost of the same grid beside the planner's, which is the check.

    python3 scripts/voxel_city.py 246 154 205 --blocked 46000 --seed 1 out/complex_like
"""

import argparse
import os
import random


def shell(blocked, x0, y0, z0, sx, sy, sz, doors, rng, dims):
    """A hollow box [x0, x0+sx) x ... one voxel thick with `doors` doorways in its walls."""
    X, Y, Z = dims
    cells = set()
    for x in range(x0, x0 + sx):
        for y in range(y0, y0 + sy):
            for z in range(z0, z0 + sz):
                on = x in (x0, x0 + sx - 1) or y in (y0, y0 + sy - 1) or z in (z0, z0 + sz - 1)
                if on and x < X and y < Y and z < Z:
                    cells.add((x, y, z))
    for _ in range(doors):
        wall = rng.randrange(4)
        w = rng.randint(2, max(2, min(sx, sy) // 3))
        h = rng.randint(2, max(2, sz - 2))
        if wall < 2:
            x = x0 if wall == 0 else x0 + sx - 1
            y = rng.randint(y0 + 1, max(y0 + 1, y0 + sy - 1 - w))
            cut = {(x, yy, zz) for yy in range(y, y + w) for zz in range(z0 + 1, z0 + 1 + h)}
        else:
            y = y0 if wall == 2 else y0 + sy - 1
            x = rng.randint(x0 + 1, max(x0 + 1, x0 + sx - 1 - w))
            cut = {(xx, y, zz) for xx in range(x, x + w) for zz in range(z0 + 1, z0 + 1 + h)}
        cells -= cut
    blocked |= cells


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("x", type=int)
    ap.add_argument("y", type=int)
    ap.add_argument("z", type=int)
    ap.add_argument("--blocked", type=int, default=46000, help="stop adding rooms past this")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--problems", type=int, default=10)
    ap.add_argument("out", help="path without extension")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    dims = (a.x, a.y, a.z)
    blocked = set()
    while len(blocked) < a.blocked:
        kind = rng.random()
        sx, sy = rng.randint(6, max(7, a.x // 6)), rng.randint(6, max(7, a.y // 6))
        sz = rng.randint(5, max(6, a.z // 8))
        x0, y0 = rng.randrange(0, a.x - sx), rng.randrange(0, a.y - sy)
        z0 = rng.randrange(0, a.z - sz)
        if kind < 0.75:
            shell(blocked, x0, y0, z0, sx, sy, sz, rng.randint(1, 4), rng, dims)
        elif kind < 0.9:
            # a slab
            blocked |= {(x, y, z0) for x in range(x0, x0 + sx) for y in range(y0, y0 + sy)}
        else:
            # a pillar
            blocked |= {(x0, y0, z) for z in range(z0, z0 + sz)}
    free = []
    while len(free) < 2 * a.problems:
        p = (rng.randrange(a.x), rng.randrange(a.y), rng.randrange(a.z))
        if p not in blocked:
            free.append(p)
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with open(a.out + ".3dmap", "w") as f:
        f.write(f"voxel {a.x} {a.y} {a.z}\n")
        for x, y, z in sorted(blocked):
            f.write(f"{x} {y} {z}\n")
    name = a.out.rsplit("/", 1)[-1] + ".3dmap"
    with open(a.out + ".3dmap.3dscen", "w") as f:
        f.write(f"version 1\n{name}\n")
        for i in range(a.problems):
            s, g = free[2 * i], free[2 * i + 1]
            f.write(f"{s[0]} {s[1]} {s[2]} {g[0]} {g[1]} {g[2]} 0 1\n")
    print(f"{a.out}.3dmap: {a.x} x {a.y} x {a.z}, {len(blocked)} blocked")


if __name__ == "__main__":
    main()
