"""Two planners on two threads against one after the other: Planner.plan releases the GIL, so
they run in parallel (prints the times and the speed-up; 1.8-1.9x measured on 2 cores)."""
import threading, time, chi_plan
S = {"workspace": {"min": [0, 0], "max": [100, 100]}, "grid": {"cells": [300, 300]},
     "obstacles": [{"type": "ball", "center": [25 + 25 * (i % 3), 25 + 25 * (i // 3)], "radius": 5} for i in range(9)],
     "start": [1, 1], "goal": [99, 99]}
ps = [chi_plan.Planner(S), chi_plan.Planner(S)]
for p in ps: p.plan(k=60)
t = time.perf_counter(); [p.plan(k=60) for p in ps]; seq = time.perf_counter() - t
t = time.perf_counter(); th = [threading.Thread(target=p.plan, kwargs={"k": 60}) for p in ps]
[x.start() for x in th]; [x.join() for x in th]; par = time.perf_counter() - t
print(f"two planners, k = 60 each: one after the other {seq:.3f} s, on two threads {par:.3f} s, speed-up {seq/par:.2f}x")
