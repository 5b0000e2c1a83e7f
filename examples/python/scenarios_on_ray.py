#!/usr/bin/env python3
"""Runs a MovingAI scenario file (.scen, 2-D; .3dscen, Warframe 3-D) on Ray and writes a CSV of
our k = 1 cost, the published optimum, their relative difference and the time per problem.

    python examples/python/scenarios_on_ray.py ../shared/maps/movingai/arena.map.scen \
        [--address ray://head:10001] [--maps DIR] [--limit N] [--out results.csv]

Without --address it starts a local Ray cluster. The map is found as the file names it
(relative to the scenario file), then by its name beside the scenario file, then under
--maps. Exits 1 if any cost differs from the published optimum by more than 1e-5 relative.
Needs ``pip install 'chi-plan[ray]'``.
"""

import argparse
import csv
import os
import sys

import chi_plan.batch


def read_scenarios(path):
    """(map name, [((start, goal), optimal, line)]) of a .scen or .3dscen file."""
    with open(path, encoding="utf-8") as f:
        lines = [l.rstrip("\r\n") for l in f]
    out, name = [], None
    three = path.endswith(".3dscen")
    body = lines[1:] if lines and lines[0].startswith("version") else lines
    if three:
        name, body = body[0].strip(), body[1:]
    for n, line in enumerate(body, start=len(lines) - len(body) + 1):
        w = line.split("\t") if "\t" in line else line.split()
        if not line.strip():
            continue
        if three:
            c = [float(x) + 0.5 for x in w[:6]]
            out.append(((c[:3], c[3:]), float(w[6]), n))
        else:
            name = w[1]
            s, g = [float(w[4]) + 0.5, float(w[5]) + 0.5], [float(w[6]) + 0.5, float(w[7]) + 0.5]
            out.append(((s, g), float(w[8]), n))
    return name, out


def resolve(name, scen, maps):
    here = os.path.dirname(os.path.abspath(scen))
    for candidate in [os.path.join(here, name), os.path.join(here, os.path.basename(name))] + (
        [os.path.join(maps, os.path.basename(name))] if maps else []
    ):
        if os.path.exists(candidate):
            return candidate
    sys.exit(f"scenarios_on_ray: map {name!r} not found beside {scen} or under --maps")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--address", help="a Ray cluster to connect to (default: start a local one)")
    ap.add_argument("--maps")
    ap.add_argument("--limit", type=int)
    ap.add_argument("--out", default="scenarios.csv")
    args = ap.parse_args()
    import ray

    if args.address:
        ray.init(address=args.address, log_to_driver=False)
    name, problems = read_scenarios(args.file)
    problems = problems[: args.limit] if args.limit else problems
    mapfile = resolve(name, args.file, args.maps)
    plans = chi_plan.batch.plan_many(mapfile, [p for p, _, _ in problems], k=1, engine="ray")
    bad = 0
    with open(args.out, "w", newline="", encoding="utf-8") as f:
        out = csv.writer(f)
        out.writerow(["line", "cost", "optimal", "rel_diff", "seconds"])
        for plan, (_, optimal, line) in zip(plans, problems):
            cost = plan[0].cost if len(plan) else float("nan")
            rel = abs(cost - optimal) / max(optimal, 1.0)
            bad += not rel <= 1e-5
            out.writerow([line, f"{cost:.8f}", optimal, f"{rel:.2e}", f"{plan.stats['seconds']:.6f}"])
    print(f"{len(problems)} problems, {len(problems) - bad} equal to the published optimum; wrote {args.out}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
