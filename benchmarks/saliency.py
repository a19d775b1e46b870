"""Benchmark: our spectral residual against OpenCV contrib's, on real photographs.

Run from the repository root::

    .venv/bin/python benchmarks/saliency.py [--repeats N] [--contrib-venv DIR]

Timings, median per 640x480 frame over all frames and rounds:

- ``ours_us``: the whole scanning path, rgb8 VGA frame -> small grey (64x48) ->
  spectral residual map -> winner-take-all -> winner scaled to the image
  (:class:`attention_bt.model.saliency.SpectralResidual`, one instance reused).
- ``contrib_us``: ``cv2.saliency.StaticSaliencySpectralResidual.computeSaliency`` with
  ImageWidth=64, ImageHeight=48 (our small size instead of its default 64x64), fed the
  SAME rgb8 VGA frame (it converts to grey itself); finding its winner is not charged
  to it, while ours includes the winner, so ``speedup = contrib_us / ours_us`` leans
  toward contrib. ``contrib_grey_us`` / ``speedup_grey_input``: contrib fed grey VGA
  input converted untimed (as figures.md measured it), the cheapest reading of contrib;
  ``speedup_with_winner`` charges that reading for its winner too.
- Three conditions, the same for both sides. The headline, "fresh": the rgb8 frame
  has just been copied into a reused buffer, as a camera driver writes it (contrib's
  grey input is then converted from it, untimed). ``*_cold_us``: straight from the
  stack of all frames (37 MB, mostly not in the cache). ``*_hot_us``: the same frame
  a second time, everything in the cache (how figures.md measured one frame).
- Contrib runs in a worker process (below); rounds of ours and of contrib alternate so
  that both see the same machine while other processes come and go.

Contrib lives in ``opencv-contrib-python-headless``, which conflicts with the
``opencv-python-headless`` of the project venv. Its venv (default
``build/contrib-venv``) is created on the first run, and the script says so:
``/usr/bin/python3 -m venv`` then ``pip install opencv-contrib-python-headless numpy``
(frames travel as ``.npy`` files, so it needs nothing else).

Frames: scikit-image's bundled photographs (astronaut, coffee, chelsea, rocket,
camera, coins, motorcycle, clock, moon, immunohistochemistry), each as four 640x480
rgb8 views (the largest centred 4:3 crop, and 70 % crops top-left, top-right and
bottom-centre), made with INTER_AREA before any timing.

Comparisons:

- ``map_correlation``: Pearson correlation of the two maps of a frame, contrib's map
  resized to our 64x48 with INTER_AREA; the median over frames.
- ``winner_agreement``: fraction of frames whose two winners (VGA pixels, pixel
  centres) lie within 80 px of each other: 1/8 of the image width, 8 pixels of the
  64-px map, about 7 deg with the front camera. ``winner_agreement_strict``: 20 px.
- ``*_vs_own_area_reference``: each implementation against itself fed a grey frame
  already reduced to 64x48 with INTER_AREA (the careful, slow anti-aliasing), same
  80 px rule: how much each one's cheap downsampling moves its winner.

The two are not the same algorithm to the letter: contrib reduces the frame with
INTER_LINEAR_EXACT (a 2x2 sample every 10 px), blurs the magnitude (5x5, sigma 8) and
then squares it; we sample a 128x96 grid and average 2x2, and square then blur
(sigma 2.5 at 64 px, as Hou & Zhang's code). ``contrib_recipe_agreement`` checks that
the difference is only that: our formula for the recombined spectrum with contrib's
downsampling and blur order, against contrib's winners.

The last line printed is one JSON object with at least ``ours_us``, ``contrib_us``,
``speedup``, ``map_correlation`` and ``winner_agreement``.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import WorldAngles
from attention_bt.model.memory import AttentionMemory
from attention_bt.model.saliency import (
    SpectralResidual,
    Winner,
    scale_to_image,
    to_small_grey,
    winner_take_all,
)

ROOT = Path(__file__).resolve().parent.parent

W, H = 640, 480
WIDTH = 64
AGREE_PX = W / 8.0  # 80 px: 8 map pixels
STRICT_PX = 20.0  # 2 map pixels
PHOTOS = (
    "astronaut",
    "coffee",
    "chelsea",
    "rocket",
    "camera",
    "coins",
    "stereo_motorcycle",
    "clock",
    "moon",
    "immunohistochemistry",
)
DEFAULT_VENV = ROOT / "build" / "contrib-venv"

# The contrib side: a worker in the other venv. It loads the frames, then answers one
# command a line on stdin with one JSON line on stdout, so that its timing rounds can
# alternate with ours and both see the same machine (other processes come and go).
CONTRIB_WORKER = r"""
import json, sys, time
import cv2
import numpy as np

frames = np.load(sys.argv[1])
width, height = int(sys.argv[2]), int(sys.argv[3])
sr = cv2.saliency.StaticSaliencySpectralResidual_create()
sr.setImageWidth(width)
sr.setImageHeight(height)
greys = [np.ascontiguousarray(cv2.cvtColor(f, cv2.COLOR_RGB2GRAY)) for f in frames]
rgbs = [np.ascontiguousarray(f) for f in frames]

def with_winner(grey):
    ok, sal = sr.computeSaliency(grey)
    return cv2.minMaxLoc(sal)[3]

rgb_buf = np.empty_like(rgbs[0])
grey_buf = np.empty_like(greys[0])

def one_round(part, mode):
    fn = with_winner if part == "winner" else sr.computeSaliency
    times = []
    for i in range(len(frames)):
        if mode == "fresh":  # the driver has just written the rgb8 frame into its buffer
            np.copyto(rgb_buf, rgbs[i])
            if part != "rgb":
                cv2.cvtColor(rgb_buf, cv2.COLOR_RGB2GRAY, dst=grey_buf)  # not timed
            item = rgb_buf if part == "rgb" else grey_buf
        else:
            item = rgbs[i] if part == "rgb" else greys[i]
            if mode == "hot":  # the same frame once before: everything in the cache
                fn(item)
        t0 = time.perf_counter_ns()
        fn(item)
        times.append(time.perf_counter_ns() - t0)
    return times

for item in greys[:5] + rgbs[:5]:
    sr.computeSaliency(item)
print(json.dumps({"ready": cv2.__version__}), flush=True)
for line in sys.stdin:
    command = line.split()
    if command[0] == "round":
        print(json.dumps({"ns": one_round(command[1], command[2])}), flush=True)
    elif command[0] == "maps":
        maps, winners = [], []
        for grey in greys:
            ok, sal = sr.computeSaliency(grey)
            x, y = cv2.minMaxLoc(sal)[3]
            winners.append([x + 0.5, y + 0.5])
            maps.append(cv2.resize(sal, (width, height), interpolation=cv2.INTER_AREA))
        np.save(command[1], np.stack(maps).astype(np.float32))
        print(json.dumps({"winners": winners, "map_shape": list(sal.shape)}), flush=True)
    elif command[0] == "area":  # its own reference: input already 64x48 by INTER_AREA
        winners = []
        for grey in greys:
            small = cv2.resize(grey, (width, height), interpolation=cv2.INTER_AREA)
            ok, sal = sr.computeSaliency(small)
            x, y = cv2.minMaxLoc(sal)[3]
            winners.append([(x + 0.5) * grey.shape[1] / width, (y + 0.5) * grey.shape[0] / height])
        print(json.dumps({"winners": winners}), flush=True)
    else:
        break
"""


# ----------------------------------------------------------------------------------
# Frames
# ----------------------------------------------------------------------------------


def _as_rgb8(loaded: object) -> np.ndarray:
    # stereo_motorcycle gives (left, right, disparity)
    image = np.asarray(loaded[0] if isinstance(loaded, tuple) else loaded)
    if image.dtype != np.uint8:
        image = (255.0 * (image - image.min()) / max(float(np.ptp(image)), 1e-9)).astype(np.uint8)
    if image.ndim == 2:
        image = np.dstack([image] * 3)
    return np.ascontiguousarray(image[:, :, :3])


def _crop_4x3(image: np.ndarray, scale: float, fx: float, fy: float) -> np.ndarray:
    """The largest 4:3 window times ``scale``, placed at fractions (fx, fy) of the slack."""
    rows, cols = image.shape[:2]
    cw = min(cols, rows * 4 // 3)
    ch = cw * 3 // 4
    cw, ch = int(cw * scale), int(ch * scale)
    x0 = int((cols - cw) * fx)
    y0 = int((rows - ch) * fy)
    window = image[y0 : y0 + ch, x0 : x0 + cw]
    return np.ascontiguousarray(cv2.resize(window, (W, H), interpolation=cv2.INTER_AREA))


def load_frames() -> tuple[np.ndarray, list[str]]:
    import skimage.data as skdata

    frames, names = [], []
    views = [
        ("full", 1.0, 0.5, 0.5),
        ("tl", 0.7, 0.0, 0.0),
        ("tr", 0.7, 1.0, 0.0),
        ("bottom", 0.7, 0.5, 1.0),
    ]
    for name in PHOTOS:
        try:
            image = _as_rgb8(getattr(skdata, name)())
        except Exception as err:  # a photo that needs a download: skip it, say so
            print(f"(skipping {name}: {type(err).__name__})")
            continue
        for view, scale, fx, fy in views:
            frames.append(_crop_4x3(image, scale, fx, fy))
            names.append(f"{name}/{view}")
    return np.stack(frames), names


# ----------------------------------------------------------------------------------
# Ours
# ----------------------------------------------------------------------------------


class Ours:
    """Our path with one reused :class:`SpectralResidual`; rounds like the worker's."""

    def __init__(self, frames: np.ndarray) -> None:
        self.sr = SpectralResidual(WIDTH)
        self.small_shape = (H * WIDTH // W, WIDTH)
        self.frames = [np.ascontiguousarray(f) for f in frames]
        self.greys = [to_small_grey(f, WIDTH) for f in self.frames]
        self._rgb_buf = np.empty_like(self.frames[0])
        for frame in self.frames[:5]:
            self.whole(frame)

    def whole(self, frame: np.ndarray) -> Winner | None:
        winner = winner_take_all(self.sr.small(frame))
        return None if winner is None else scale_to_image(winner, self.small_shape, (H, W))

    def small_grey(self, frame: np.ndarray) -> np.ndarray:
        return to_small_grey(frame, WIDTH)

    def round(self, part: str, mode: str) -> list[int]:
        """One timing per frame; ``mode`` fresh, cold or hot as in the worker."""
        fn: Callable[[np.ndarray], object]
        fn, items = {
            "whole": (self.whole, self.frames),
            "small_grey": (self.small_grey, self.frames),
            "transform": (self.sr.of_small_grey, self.greys),
        }[part]
        times = []
        for i, item in enumerate(items):
            if mode == "fresh":  # the driver has just written the rgb8 frame
                np.copyto(self._rgb_buf, self.frames[i])
                if part != "transform":
                    item = self._rgb_buf
            elif mode == "hot":  # the same frame once before: everything in the cache
                fn(item)
            t0 = time.perf_counter_ns()
            fn(item)
            times.append(time.perf_counter_ns() - t0)
        return times

    def maps_and_winners(self) -> tuple[np.ndarray, list[tuple[float, float]]]:
        maps = np.stack([self.sr.small(f) for f in self.frames])
        return maps, [self._winner(m) for m in maps]

    def area_winners(self) -> list[tuple[float, float]]:
        """Our reference: the same transform on an INTER_AREA-downsampled grey frame."""
        winners = []
        for frame in self.frames:
            grey = cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
            small = cv2.resize(grey, self.small_shape[::-1], interpolation=cv2.INTER_AREA)
            winners.append(self._winner(self.sr.of_small_grey(small.astype(np.float32))))
        return winners

    def _winner(self, sal: np.ndarray) -> tuple[float, float]:
        w = winner_take_all(sal)
        assert w is not None, "a photograph always has a winner"
        full = scale_to_image(w, self.small_shape, (H, W))
        return full.x, full.y


def time_memory(samples: int) -> float:
    """apply_to_map with 10 remembered winners on a 64x48 map, median us."""
    config = AttentionConfig()
    camera = config.camera_spec("FrontCamera")
    memory = AttentionMemory.for_scanning(config)
    rng = np.random.default_rng(1)
    for i in range(10):
        memory.remember(WorldAngles(rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3)), 9 * i)
    sal = rng.random((48, 64), dtype=np.float32)
    head = WorldAngles(0.05, -0.1)
    for _ in range(50):
        memory.apply_to_map(sal, camera, head, 95)
    times = []
    for _ in range(samples):
        t0 = time.perf_counter_ns()
        memory.apply_to_map(sal, camera, head, 95)
        times.append(time.perf_counter_ns() - t0)
    assert len(memory) == 10
    return float(np.median(times)) / 1e3


# ----------------------------------------------------------------------------------
# Contrib
# ----------------------------------------------------------------------------------


def ensure_contrib_venv(venv: Path) -> Path:
    """The contrib venv's python; the venv is created first if it is missing or broken."""
    python = venv / "bin" / "python"
    probe = "import cv2, numpy; cv2.saliency.StaticSaliencySpectralResidual_create()"
    check = [str(python), "-c", probe]
    if python.exists() and subprocess.run(check, capture_output=True).returncode == 0:
        return python
    print(f"Creating the contrib venv at {venv} (first run; pip needs its package index) ...")
    venv.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run(["/usr/bin/python3", "-m", "venv", str(venv)], check=True)
    pip = [str(python), "-m", "pip", "install", "--quiet"]
    subprocess.run([*pip, "opencv-contrib-python-headless", "numpy"], check=True)
    subprocess.run(check, check=True)
    print("... contrib venv ready.")
    return python


class Contrib:
    """The worker process in the contrib venv, driven one JSON line at a time."""

    def __init__(self, python: Path, frames: np.ndarray, tmp: Path) -> None:
        frames_file = tmp / "frames.npy"
        script = tmp / "contrib_worker.py"
        np.save(frames_file, frames)
        script.write_text(CONTRIB_WORKER)
        self.tmp = tmp
        args = [str(python), str(script), str(frames_file), str(WIDTH), str(H * WIDTH // W)]
        self.proc = subprocess.Popen(
            args, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1
        )
        self.version = str(self._ask(None)["ready"])

    def _ask(self, command: str | None) -> dict[str, Any]:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        if command is not None:
            self.proc.stdin.write(command + "\n")
            self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"contrib worker died (exit code {self.proc.wait()})")
        answer: dict[str, Any] = json.loads(line)
        return answer

    def round(self, part: str, mode: str) -> list[int]:
        return [int(ns) for ns in self._ask(f"round {part} {mode}")["ns"]]

    def maps_and_winners(self) -> tuple[np.ndarray, list[tuple[float, float]], list[int]]:
        maps_file = self.tmp / "contrib_maps.npy"
        answer = self._ask(f"maps {maps_file}")
        winners = [(float(x), float(y)) for x, y in answer["winners"]]
        return np.load(maps_file), winners, [int(n) for n in answer["map_shape"]]

    def area_winners(self) -> list[tuple[float, float]]:
        return [(float(x), float(y)) for x, y in self._ask("area")["winners"]]

    def close(self) -> None:
        self._ask_quit()

    def _ask_quit(self) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write("quit\n")
        self.proc.stdin.flush()
        self.proc.wait(timeout=30)


# ----------------------------------------------------------------------------------
# Report
# ----------------------------------------------------------------------------------


def pearson(a: np.ndarray, b: np.ndarray) -> float:
    x = a.ravel().astype(np.float64)
    y = b.ravel().astype(np.float64)
    if x.std() == 0.0 or y.std() == 0.0:
        return float("nan")
    return float(np.corrcoef(x, y)[0, 1])


def contrib_recipe_winner(frame: np.ndarray) -> tuple[float, float]:
    """Our spectrum formula, F * exp(-mean3x3(log A)), with contrib's other choices."""
    grey = cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
    small = cv2.resize(grey, (WIDTH, H * WIDTH // W), interpolation=cv2.INTER_LINEAR_EXACT)
    spec = cv2.dft(small.astype(np.float64), flags=cv2.DFT_COMPLEX_OUTPUT)
    power = spec[:, :, 0] ** 2 + spec[:, :, 1] ** 2
    power += 1e-6 * (power.sum() - power[0, 0]) / (power.size - 1) + 1e-30
    spec *= np.exp(-0.5 * cv2.blur(np.log(power), (3, 3)))[:, :, None]
    back = cv2.idft(spec, flags=cv2.DFT_COMPLEX_OUTPUT)
    magnitude = np.sqrt(back[:, :, 0] ** 2 + back[:, :, 1] ** 2)
    sal = cv2.GaussianBlur(magnitude, (5, 5), 8) ** 2  # blur, then square
    row, col = np.unravel_index(int(np.argmax(sal)), sal.shape)
    return (col + 0.5) * W / sal.shape[1], (row + 0.5) * H / sal.shape[0]


def agreement(a: list[tuple[float, float]], b: list[tuple[float, float]]) -> float:
    """Fraction of frames whose winners lie within AGREE_PX of each other."""
    close = [math.hypot(p[0] - q[0], p[1] - q[1]) <= AGREE_PX for p, q in zip(a, b, strict=True)]
    return sum(close) / len(close)


def median_us(times: list[int]) -> float:
    return float(np.median(times)) / 1e3


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=30, help="timing rounds over all frames")
    parser.add_argument("--contrib-venv", type=Path, default=DEFAULT_VENV)
    args = parser.parse_args(argv)

    frames, names = load_frames()
    python = ensure_contrib_venv(args.contrib_venv)
    ours = Ours(frames)
    times: dict[str, list[int]] = {}
    with tempfile.TemporaryDirectory(prefix="saliency-bench-") as tmp:
        contrib = Contrib(python, frames, Path(tmp))
        try:
            plan: list[tuple[str, Ours | Contrib, str, str]] = [
                ("ours", ours, "whole", "fresh"),
                ("contrib", contrib, "grey", "fresh"),
                ("ours_cold", ours, "whole", "cold"),
                ("contrib_cold", contrib, "grey", "cold"),
                ("ours_hot", ours, "whole", "hot"),
                ("contrib_hot", contrib, "grey", "hot"),
                ("ours_small_grey", ours, "small_grey", "fresh"),
                ("ours_transform", ours, "transform", "fresh"),
                ("contrib_rgb", contrib, "rgb", "fresh"),
                ("contrib_winner", contrib, "winner", "fresh"),
            ]
            for _ in range(args.repeats):  # alternate, so both see the same machine
                for key, side, part, mode in plan:
                    times.setdefault(key, []).extend(side.round(part, mode))
            their_maps, theirs, their_shape = contrib.maps_and_winners()
            their_area = contrib.area_winners()
        finally:
            contrib.close()
    memory_us = time_memory(200 * args.repeats)
    our_maps, ours_w = ours.maps_and_winners()
    our_area = ours.area_winners()

    correlations = [pearson(a, b) for a, b in zip(our_maps, their_maps, strict=True)]
    distances = [math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in zip(ours_w, theirs, strict=True)]
    agree = sum(d <= AGREE_PX for d in distances) / len(distances)
    ours_vs_area = agreement(ours_w, our_area)
    contrib_vs_area = agreement(theirs, their_area)
    recipe = agreement([contrib_recipe_winner(f) for f in frames], theirs)
    strict = sum(d <= STRICT_PX for d in distances) / len(distances)
    us = {key: median_us(value) for key, value in times.items()}

    print(f"{len(frames)} frames of 640x480 rgb8, {args.repeats} alternating rounds")
    print(f"OpenCV {cv2.__version__} (ours), {contrib.version} (contrib, map {their_shape})")
    print()
    print(f"{'frame':28s} {'corr':>6s} {'ours (x, y)':>14s} {'contrib (x, y)':>16s} {'dist':>6s}")
    for name, c, a, b, d in zip(names, correlations, ours_w, theirs, distances, strict=True):
        mark = "" if d <= AGREE_PX else "  differ"
        print(
            f"{name:28s} {c:6.3f} {a[0]:6.0f},{a[1]:6.0f}  {b[0]:7.0f},{b[1]:7.0f} {d:6.0f}{mark}"
        )
    print()
    rows = [
        ("ours: rgb8 frame -> winner in the image", us["ours"]),
        ("  of which rgb8 -> 64x48 grey", us["ours_small_grey"]),
        ("  of which the transform at 64x48", us["ours_transform"]),
        ("contrib computeSaliency, grey input", us["contrib"]),
        ("contrib computeSaliency, rgb8 input", us["contrib_rgb"]),
        ("contrib grey input + finding its winner", us["contrib_winner"]),
        ("ours, frame not in the cache", us["ours_cold"]),
        ("contrib grey input, frame not in the cache", us["contrib_cold"]),
        ("ours, the same frame again (all in cache)", us["ours_hot"]),
        ("contrib grey input, the same frame again", us["contrib_hot"]),
        ("memory.apply_to_map, 10 entries, 64x48", memory_us),
    ]
    print(f"{'median per frame':44s} {'us':>8s}")
    for label, value in rows:
        print(f"{label:44s} {value:8.1f}")
    print()
    speedup = us["contrib_rgb"] / us["ours"]
    speedup_grey = us["contrib"] / us["ours"]
    speedup_cold = us["contrib_cold"] / us["ours_cold"]
    speedup_winner = us["contrib_winner"] / us["ours"]
    speedup_hot = us["contrib_hot"] / us["ours_hot"]
    median_corr = statistics.median(correlations)
    print(f"speedup, contrib / ours, both from the same rgb8 frame: {speedup:.2f}x")
    print(f"  contrib given grey input for free / ours from rgb8: {speedup_grey:.2f}x")
    print(f"  the same with frames not in the cache: {speedup_cold:.2f}x")
    print(f"  the same frame twice, all in the cache (figures.md's case): {speedup_hot:.2f}x")
    print(f"  contrib charged for finding its winner too: {speedup_winner:.2f}x")
    print(f"map correlation: median {median_corr:.3f}, min {min(correlations):.3f}")
    print(
        f"winners within {AGREE_PX:.0f} px: {agree:.0%} of frames; within {STRICT_PX:.0f} px: "
        f"{strict:.0%}; median distance {statistics.median(distances):.0f} px"
    )
    print(
        f"each against itself on INTER_AREA input (the careful, slow downsampling): "
        f"ours {ours_vs_area:.0%}, contrib {contrib_vs_area:.0%} of frames within "
        f"{AGREE_PX:.0f} px"
    )
    print(f"our formula with contrib's downsampling and blur order: {recipe:.0%} agree with it")
    summary = {
        "frames": len(frames),
        "ours_us": round(us["ours"], 1),
        "contrib_us": round(us["contrib_rgb"], 1),
        "speedup": round(speedup, 2),
        "contrib_grey_us": round(us["contrib"], 1),
        "speedup_grey_input": round(speedup_grey, 2),
        "ours_cold_us": round(us["ours_cold"], 1),
        "contrib_cold_us": round(us["contrib_cold"], 1),
        "speedup_cold": round(speedup_cold, 2),
        "speedup_with_winner": round(speedup_winner, 2),
        "ours_hot_us": round(us["ours_hot"], 1),
        "contrib_hot_us": round(us["contrib_hot"], 1),
        "speedup_hot": round(speedup_hot, 2),
        "map_correlation": round(median_corr, 3),
        "winner_agreement": round(agree, 3),
        "winner_agreement_strict": round(strict, 3),
        "winner_distance_median_px": round(statistics.median(distances), 1),
        "ours_small_grey_us": round(us["ours_small_grey"], 1),
        "ours_transform_us": round(us["ours_transform"], 1),
        "contrib_with_winner_us": round(us["contrib_winner"], 1),
        "memory_apply_10_us": round(memory_us, 1),
        "ours_vs_own_area_reference": round(ours_vs_area, 3),
        "contrib_vs_own_area_reference": round(contrib_vs_area, 3),
        "contrib_recipe_agreement": round(recipe, 3),
    }
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
