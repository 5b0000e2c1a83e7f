#!/usr/bin/env python3
"""Synthetic MovingAI octile maps (.map) and a scenario file (.map.scen) for each.

For measuring the planner on maps of shapes and sizes the shipped four do not cover:

* `random N P`: an N x N map with each cell blocked with probability P percent (MovingAI's
  random maps are 512 x 512 at 10-40 %); thousands of one-cell holes.
* `maze N W`: a maze of corridors W cells wide (depth-first carving), walls joined to the
  border: few holes but long detours.
* `rooms N R`: an N x N map cut into R x R rooms by walls with doorways; pillars inside.

The scenario's `optimal` column is 0 (unknown); its last line is a problem between opposite
corners, the one `chi-plan bench --scenario` measures (A* beside the planner, on the same
grid, is the check).

    python3 scripts/grid_maps.py random 1024 10 --seed 1 out/random1024-10
"""

import argparse
import os
import random


def random_map(n, p, rng):
    return [[rng.random() * 100 < p for _ in range(n)] for _ in range(n)]


def maze_map(n, w, rng):
    cell = w + 1
    m = n // cell
    g = [[True] * n for _ in range(n)]
    seen = [[False] * m for _ in range(m)]

    def carve(cx, cy):
        x0, y0 = cx * cell + 1, cy * cell + 1
        for y in range(y0, min(n, y0 + w)):
            for x in range(x0, min(n, x0 + w)):
                g[y][x] = False

    stack = [(0, 0)]
    seen[0][0] = True
    carve(0, 0)
    while stack:
        cx, cy = stack[-1]
        nbrs = [(cx + dx, cy + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if 0 <= cx + dx < m and 0 <= cy + dy < m and not seen[cy + dy][cx + dx]]
        if not nbrs:
            stack.pop()
            continue
        nx, ny = rng.choice(nbrs)
        seen[ny][nx] = True
        carve(nx, ny)
        # open the wall between the two cells
        x0 = min(cx, nx) * cell + 1
        y0 = min(cy, ny) * cell + 1
        if nx != cx:
            for y in range(y0, y0 + w):
                g[y][x0 + w] = False
        else:
            for x in range(x0, x0 + w):
                g[y0 + w][x] = False
        stack.append((nx, ny))
    # a few extra openings make loops, hence holes
    for _ in range(m * m // 10):
        cx, cy = rng.randrange(m - 1), rng.randrange(m - 1)
        x0, y0 = cx * cell + 1, cy * cell + 1
        for k in range(w):
            g[y0 + k][x0 + w] = False
    return g


def rooms_map(n, r, rng):
    g = [[False] * n for _ in range(n)]
    for k in range(0, n, r):
        for i in range(n):
            g[k][i] = True
            g[i][k] = True
    for ry in range(0, n, r):
        for rx in range(0, n, r):
            for _ in range(2):
                d = rng.randint(1, max(1, r - 4))
                if rng.random() < 0.5 and rx + d < n:
                    for y in range(ry, min(n, ry + 1)):
                        for x in range(rx + d, min(n, rx + d + 3)):
                            g[y][x] = False
                elif ry + d < n:
                    for y in range(ry + d, min(n, ry + d + 3)):
                        g[y][rx] = False
            for _ in range(rng.randint(0, 3)):
                px, py = rx + rng.randint(2, max(2, r - 3)), ry + rng.randint(2, max(2, r - 3))
                if px < n and py < n:
                    g[py][px] = True
    return g


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("kind", choices=["random", "maze", "rooms"])
    ap.add_argument("n", type=int)
    ap.add_argument("param", type=int, help="percent blocked / corridor width / room size")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--problems", type=int, default=10)
    ap.add_argument("out", help="path without extension")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    g = {"random": random_map, "maze": maze_map, "rooms": rooms_map}[a.kind](a.n, a.param, rng)

    def free_near(x, y):
        for r in range(a.n):
            for yy in range(max(0, y - r), min(a.n, y + r + 1)):
                for xx in range(max(0, x - r), min(a.n, x + r + 1)):
                    if not g[yy][xx]:
                        return xx, yy
        raise SystemExit("no free cell")

    problems = []
    for _ in range(a.problems - 1):
        problems.append(free_near(rng.randrange(a.n), rng.randrange(a.n))
                        + free_near(rng.randrange(a.n), rng.randrange(a.n)))
    problems.append(free_near(1, 1) + free_near(a.n - 2, a.n - 2))
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with open(a.out + ".map", "w") as f:
        f.write(f"type octile\nheight {a.n}\nwidth {a.n}\nmap\n")
        for row in g:
            f.write("".join("@" if b else "." for b in row) + "\n")
    name = a.out.rsplit("/", 1)[-1] + ".map"
    with open(a.out + ".map.scen", "w") as f:
        f.write("version 1\n")
        for sx, sy, gx, gy in problems:
            f.write(f"0\t{name}\t{a.n}\t{a.n}\t{sx}\t{sy}\t{gx}\t{gy}\t0\n")
    print(f"{a.out}.map: {a.kind} {a.n} x {a.n}, {sum(map(sum, g))} blocked")


if __name__ == "__main__":
    main()
