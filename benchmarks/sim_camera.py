"""Benchmark: what one simulated camera frame costs (the simulator renders 30 a second).

Run from the repository root::

    .venv/bin/python benchmarks/sim_camera.py [--frames N]

Renders 640x480 frames from the panorama of scikit-image's photographs with ten
people drawn in (:class:`attention_bt.sim.camera.SimCamera`), the head sweeping, and
prints the per-frame time (median and p90 over ``--frames``, after one warm-up frame).
The design budget is 10 ms a frame, a third of a 30 Hz camera's period on one core.
The last line is one JSON object: ``render_ms_p50``, ``render_ms_p90``,
``budget_ms``, ``frames``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.sim.camera import Panorama, SimCamera
from attention_bt.sim.world import Person, Waypoint, observe

BUDGET_MS = 10.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=200, help="frames to time")
    args = parser.parse_args()
    spec = AttentionConfig().camera_spec("RealSenseCamera")
    camera = SimCamera(spec, Panorama())
    people = [Person(id=str(i), path=(Waypoint(0.0, 2.0, 0.3 * i - 1.5),)) for i in range(10)]
    views = observe(people, 0.0, HeadAngles(0.0, -0.2), Pose2D(0.0, 0.0, 0.0), spec)
    camera.render(0.0, -0.2, views)  # warm-up: buffers, caches
    times = []
    for k in range(args.frames):
        start = time.perf_counter()
        camera.render(0.005 * k, -0.2, views)
        times.append((time.perf_counter() - start) * 1000.0)
    times.sort()
    p50 = statistics.median(times)
    p90 = times[int(0.9 * (len(times) - 1))]
    print(f"simulated camera frame, 640x480, 10 people: {p50:.2f} ms median, {p90:.2f} ms p90")
    print(f"budget {BUDGET_MS:.0f} ms a frame: {'ok' if p90 <= BUDGET_MS else 'MISS'}")
    figures = {
        "render_ms_p50": round(p50, 3),
        "render_ms_p90": round(p90, 3),
        "budget_ms": BUDGET_MS,
        "frames": len(times),
    }
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
