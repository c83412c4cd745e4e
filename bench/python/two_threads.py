"""Two Python threads rendering different scenes at once (issue 20): the
time of 10 frames on one thread, then of 10 frames on each of two threads
with a Renderer(threads=1) each, and how much of one thread's time inside
render() the other was inside render() too (none if render held the GIL).
A measurement for docs/performance.md, never a test:
PYTHONPATH=build/release/python /usr/bin/python3 bench/python/two_threads.py
"""
import threading, time, statistics, illum
base = {
    "image": {"width": 640, "height": 480, "samples": 4},
    "camera": {"position": [0, 0, 3.6], "target": [0, 0, 0], "fov_y": 40},
    "materials": {"m": {"model": "phong", "kd": [0.8, 0.3, 0.2], "ks": [0.6, 0.6, 0.6], "shininess": 20}},
    "lights": [{"type": "point", "position": [2, 2, 4], "intensity": 1.5, "shadow": {"resolution": 1024}}],
    "objects": [{"primitive": "sphere", "material": "m", "segments": 256, "rings": 128},
                {"primitive": "plane", "size": 6, "transform": {"translate": [0, -1, 0]}}],
}
scenes = [illum.Scene.from_dict(base), illum.Scene.from_dict(base)]
scenes[1].material("m").shininess = 100
def one(r, s, n):
    for _ in range(n): r.render(s)
N = 10
rs = [illum.Renderer(threads=1), illum.Renderer(threads=1)]
for r, s in zip(rs, scenes): r.render(s)
singles, pairs = [], []
for trial in range(5):
    t = time.perf_counter(); one(rs[0], scenes[0], N); singles.append(time.perf_counter() - t)
    th = [threading.Thread(target=one, args=(rs[i], scenes[i], N)) for i in range(2)]
    t = time.perf_counter()
    for x in th: x.start()
    for x in th: x.join()
    pairs.append(time.perf_counter() - t)
s, p = statistics.median(singles), statistics.median(pairs)
print(f"one thread, {N} frames: {s*1000:.0f} ms; two threads, {N} frames each: {p*1000:.0f} ms; ratio {p/s:.2f}")
# Overlap of the two threads' render() calls: impossible if render held the GIL.
intervals = [[], []]
def timed(i):
    for _ in range(N):
        t0 = time.perf_counter(); rs[i].render(scenes[i]); intervals[i].append((t0, time.perf_counter()))
th = [threading.Thread(target=timed, args=(i,)) for i in range(2)]
for x in th: x.start()
for x in th: x.join()
overlap = sum(max(0, min(a1, b1) - max(a0, b0)) for a0, a1 in intervals[0] for b0, b1 in intervals[1])
busy = sum(b - a for a, b in intervals[0])
print(f"thread 0 spent {busy*1000:.0f} ms inside render(), {overlap*1000:.0f} ms of it while thread 1 was inside render() too ({overlap/busy:.0%})")
