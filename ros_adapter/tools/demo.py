"""attention-demo: the whole attention controller against the simulated Pepper and world.

It starts a ROS master if none answers at ``ROS_MASTER_URI``, the attention node, and
for each phase the simulator with that phase's scenario; it sets the mode through the
real ``/overtAttention/set_mode`` service and narrates what the robot does, checked
against the simulator's ground truth:

1. social: visitors arrive and talk in turn (scenarios/demo.yaml);
2. scanning: an empty room (scenarios/nobody.yaml);
3. seeking: someone silent on the left, a little behind (scenarios/seek_left.yaml);
4. location: a point on the left, at table height;
5. disabled: the head centres and stays still.

Each phase begins by saying what happens and what to watch for (``demo_phases``), and
ends with its outcome; the summary at the end repeats each phase's outcome.

Live, the terminal shows the node's tree (as ``attention-watch`` does, fitted to the
terminal the same way) under the phase's narration, which stays on screen for the
whole phase. ``--headless`` prints only the narration and a summary; ``--duration S``
fits the phases into about S seconds, each given at least the time it needs to show
its outcome (``demo_phases.phase_seconds``). Ctrl-C (or SIGTERM, or SIGHUP when the
terminal closes) stops everything the demo started, and the demo exits with 130.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import textwrap
import threading
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from .demo_phases import PHASES, Phase, phase_seconds
from .launcher import Launcher
from .terminal import view_size

REPO = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
SCENARIOS = REPO / "scenarios"
CLEAR = "\033[H\033[2J"


@dataclass
class Observations:
    """What the demo hears from the node and the simulator (filled by callbacks)."""

    lock: threading.Lock = field(default_factory=threading.Lock)
    status: tuple[str, int] | None = None
    truth: dict[str, Any] | None = None
    snapshot: dict[str, Any] | None = None


def _on_looking(truth: dict[str, Any]) -> str | None:
    """The person the camera points at (within 8 degrees), from the ground truth."""
    best = None
    for person in truth.get("people", []):
        off = math.hypot(person.get("camera_yaw_deg", 180.0), person.get("camera_pitch_deg", 0.0))
        if person.get("visible") and off <= 8.0 and (best is None or off < best[1]):
            best = (person["id"], off)
    return best[0] if best else None


class Demo:
    def __init__(self, args: argparse.Namespace) -> None:
        self.args = args
        self.started = time.monotonic()
        self.lines: list[str] = []
        self.pinned: list[str] = []  # the phase under way: what happens, what to watch for
        self.since = 0  # the index in ``lines`` of the phase's first line
        self.obs = Observations()
        self.summary: list[str] = []

    # -- output --------------------------------------------------------------------

    def say(self, text: str, pin: bool = False) -> None:
        """Narrate ``text``; ``pin``: keep it on the live screen for the whole phase."""
        line = f"[{time.monotonic() - self.started:6.1f} s] {text}"
        self.lines.append(line)
        if pin:
            self.pinned.append(line)
        if self.args.headless:
            print(line, flush=True)

    def draw(self) -> None:
        """The narration's last lines, then the live tree, fitted to the terminal."""
        if self.args.headless:
            return
        from trees.render import render
        from trees.screen import fit

        with self.obs.lock:
            snap = self.obs.snapshot
        width, height = view_size(None, None, sys.stdout.isatty())
        events = [line for line in self.lines[self.since :] if line not in self.pinned][-5:]
        narration = [*wrapped(self.pinned, width), *events]
        screen = fit(["attention-demo (Ctrl-C to stop)", *narration, ""], width, height)
        if snap is not None:
            below = None if height is None else max(height - len(screen), 0)
            screen.extend(render(snap, colour=True, width=width, height=below).splitlines())
        # no newline after the last line: one would scroll the top off a full screen
        print(CLEAR + "\n".join(screen), end="", flush=True)

    # -- ROS -----------------------------------------------------------------------

    def connect(self) -> None:
        import rospy
        from cssr_system.msg import Status
        from std_msgs.msg import String

        rospy.init_node("attention_demo", anonymous=True, disable_signals=True)
        obs = self.obs

        def on_status(msg: Any) -> None:
            with obs.lock:
                obs.status = (msg.state, int(msg.value))

        def on_truth(msg: Any) -> None:
            with obs.lock:
                obs.truth = json.loads(msg.data)

        def on_tree(msg: Any) -> None:
            with obs.lock:
                obs.snapshot = json.loads(msg.data)

        rospy.Subscriber("/overtAttention/mode", Status, on_status, queue_size=10)
        rospy.Subscriber("/attention_sim/ground_truth", String, on_truth, queue_size=1)
        rospy.Subscriber("/overtAttention/tree", String, on_tree, queue_size=1)

    def set_mode(self, phase: Phase) -> bool:
        import rospy
        from cssr_system.srv import setMode

        rospy.wait_for_service("/overtAttention/set_mode", timeout=30)
        reply = rospy.ServiceProxy("/overtAttention/set_mode", setMode)(phase.mode, *phase.location)
        return int(reply.mode_set_success) == 1

    # -- phases --------------------------------------------------------------------

    def run_phase(self, phase: Phase, seconds: float, procs: Launcher) -> None:
        sim = procs.start(
            [
                str(BIN / "attention-sim"),
                "--scenario",
                str(SCENARIOS / phase.scenario),
                "--seed",
                str(self.args.seed),
            ],
            log=f"sim-{phase.mode}",
        )
        self._wait_truth(phase.scenario)
        self._wait_node_hears_it()
        self.pinned, self.since = [], len(self.lines)
        self.say(f"--- {phase.mode}: {phase.story}", pin=True)
        self.say(f"    watch for {phase.watch}", pin=True)
        if not self.set_mode(phase):
            self.say(f"the node refused {phase.mode}")
            self.summary.append(f"{phase.mode}: refused")
            procs.stop(sim)
            return
        stats = PhaseStats(phase)
        end = time.monotonic() + seconds
        next_draw = 0.0
        while time.monotonic() < end:
            with self.obs.lock:
                status, truth = self.obs.status, self.obs.truth
            for event in stats.observe(status, truth):
                self.say(event)
            if stats.finished:
                break
            if time.monotonic() >= next_draw:
                self.draw()
                next_draw = time.monotonic() + 0.2
            time.sleep(0.05)
        self.summary.append(f"{phase.mode}: {stats.summary()}")
        self.say(self.summary[-1])
        procs.stop(sim)

    def _wait_node_hears_it(self, timeout: float = 20.0) -> None:
        """Until the node's own snapshot shows fresh joint states and pose: those of this
        phase's simulator. Each phase starts a new one, where the robot stands at the
        scenario's start; a request the node planned with the last simulator's pose (the
        base turned 180 deg by seeking) sent the location phase's head the wrong way."""
        fresh_s = 0.3  # the previous simulator stopped seconds ago; this one's are new
        with self.obs.lock:
            self.obs.snapshot = None
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.obs.lock:
                snap = self.obs.snapshot
            ages: dict[str, Any] = (snap.get("input_ages") if snap else None) or {}
            if all(
                isinstance(ages.get(k), float | int) and ages[k] <= fresh_s
                for k in ("joints", "pose")
            ):
                return
            time.sleep(0.05)
        raise RuntimeError("the node did not hear the new simulator (see the logs)")

    def _wait_truth(self, scenario: str, timeout: float = 20.0) -> None:
        with self.obs.lock:
            self.obs.truth = None
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.obs.lock:
                if self.obs.truth is not None:
                    return
            time.sleep(0.05)
        raise RuntimeError(f"the simulator did not start with {scenario} (see its log)")


def wrapped(lines: list[str], width: int | None) -> list[str]:
    """``lines`` wrapped to ``width`` (None: as they are), each continuation indented
    under the text after the time stamp."""
    if width is None:
        return list(lines)
    out = []
    for line in lines:
        out.extend(textwrap.wrap(line, max(width, 20), subsequent_indent=" " * 15) or [""])
    return out


class PhaseStats:
    """Turns status and ground truth into narration and a one-line summary."""

    def __init__(self, phase: Phase) -> None:
        self.phase = phase
        self.t0 = time.monotonic()
        self.last_status: tuple[str, int] | None = None
        self.looking: str | None = None
        self.samples = 0
        self.on_person = 0
        self.directions: list[float] = []
        self.errors: list[float] = []
        self.goals_at_start: int | None = None
        self.goals = 0
        self.turn_from: float | None = None  # the base's heading when its turn began
        self.finished = False
        self.outcome = ""

    def observe(self, status: tuple[str, int] | None, truth: dict[str, Any] | None) -> list[str]:
        events = []
        if status is not None and status != self.last_status and status[0] == self.phase.mode:
            self.last_status = status
            events.append(f"status {status[0]}/{status[1]}")
            if self.phase.mode == "seeking" and status[1] in (2, 3):
                self.outcome = "found mutual gaze" if status[1] == 2 else "nobody found"
                self.outcome += f" after {time.monotonic() - self.t0:.1f} s"
                self.finished = True
        if truth is None:
            return events
        self.samples += 1
        who = _on_looking(truth)
        if who is not None:
            self.on_person += 1
        if who != self.looking and self.phase.mode in ("social", "seeking"):
            speaking = ", ".join(truth.get("speaking", [])) or "nobody"
            events.append(
                f"looking at {'person ' + who if who else 'nobody'} (speaking: {speaking})"
            )
        self.looking = who
        turned = self._base_turn(truth)
        if turned is not None:
            events.append(turned)
        yaw = float(truth["camera"]["world_yaw_deg"])
        if not self.directions or min(abs(yaw - d) for d in self.directions) > 10.0:
            self.directions.append(yaw)
            if self.phase.mode == "scanning":
                events.append(f"looking toward {yaw:+.0f} deg")
        goals = int(truth.get("head_goals", {}).get("goals", 0))
        centred = self.last_status == ("disabled", 2)
        if centred and self.goals_at_start is None:
            self.goals_at_start = goals
        if self.goals_at_start is not None:
            self.goals = goals - self.goals_at_start
        if self.phase.mode == "location":
            self.errors.append(self._aim_error(truth))
        return events

    def _base_turn(self, truth: dict[str, Any]) -> str | None:
        """How far the base turned, once a turn has ended (None: no turn ended now)."""
        heading = float(truth["base"]["theta_deg"])
        turning = abs(float(truth.get("base_angular_velocity_deg", 0.0))) > 1.0
        if turning and self.turn_from is None:
            self.turn_from = heading
        if turning or self.turn_from is None:
            return None
        turn = (heading - self.turn_from + 180.0) % 360.0 - 180.0
        self.turn_from = None
        if abs(turn) < 5.0:
            return None
        side = "left" if turn > 0 else "right"
        return f"the base turned {abs(turn):.0f} deg to the {side} (heading {heading:+.0f} deg)"

    def _aim_error(self, truth: dict[str, Any]) -> float:
        import numpy as np

        from attention_bt.model.geometry import HeadAngles, Pose2D
        from attention_bt.model.kinematics import aim_error

        base, head = truth["base"], truth["head"]
        pose = Pose2D.from_wire(base["x"], base["y"], base["theta_deg"])
        angles = HeadAngles(math.radians(head["yaw_deg"]), math.radians(head["pitch_deg"]))
        return math.degrees(aim_error(angles, pose, np.array(self.phase.location)))

    def summary(self) -> str:
        share = self.on_person / self.samples if self.samples else 0.0
        mode = self.phase.mode
        if mode == "social":
            return f"camera on a person {share:.0%} of the time"
        if mode == "scanning":
            return f"looked in {len(self.directions)} distinct directions"
        if mode == "seeking":
            return self.outcome or "search still going when the phase ended"
        if mode == "location":
            last = self.errors[-1] if self.errors else float("nan")
            return f"camera ray {last:.2f} deg from the point at the end"
        return f"{self.goals} head goals after centring"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="attention-demo", description=__doc__.splitlines()[0])
    parser.add_argument("--headless", action="store_true", help="narration only, no live tree")
    parser.add_argument(
        "--duration",
        type=float,
        default=None,
        help="fit all phases into about this many seconds, each given at least the time "
        "it needs to show its outcome",
    )
    parser.add_argument(
        "--mode",
        choices=[p.mode for p in PHASES],
        action="append",
        help="run only this phase (repeatable)",
    )
    parser.add_argument(
        "--scenario",
        default=None,
        help="scenario file for the chosen phases (default: each phase's own)",
    )
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    phases: list[Phase] = [p for p in PHASES if not args.mode or p.mode in args.mode]
    if args.scenario:
        scenario = str(Path(args.scenario).resolve())
        phases = [replace(p, scenario=scenario) for p in phases]
    seconds = phase_seconds(phases, args.duration)

    os.environ.setdefault("ROS_MASTER_URI", "http://127.0.0.1:11311/")
    os.environ.setdefault("ROS_IP", "127.0.0.1")
    log_dir = Path(os.environ.get("ROS_LOG_DIR", Path.home() / ".ros" / "log")) / "attention-demo"
    demo = Demo(args)
    code = 0
    # The launcher stops everything the demo started on the way out of this block, and
    # turns SIGTERM, SIGINT and SIGHUP into a KeyboardInterrupt (Stopped) here.
    with Launcher(os.environ, log_dir) as procs:
        try:
            if procs.ensure_master():
                demo.say(f"started a ROS master at {procs.uri}")
            else:
                demo.say(f"using the ROS master at {procs.uri}")
            procs.start(
                [str(BIN / "attention-node"), "_platform:=simulator", "_seekingDwellTime:=0.8"],
                log="node",
            )
            demo.connect()
            demo.say(f"logs in {log_dir}")
            for phase, length in zip(phases, seconds, strict=True):
                demo.run_phase(phase, length, procs)
            demo.say("summary: " + "; ".join(demo.summary))
        except KeyboardInterrupt:
            demo.say("interrupted: stopping everything the demo started")
            code = 130
        except Exception as err:  # report, clean up, and exit non-zero
            demo.say(f"demo failed: {err}")
            code = 1
        finally:
            try:
                import rospy

                rospy.signal_shutdown("demo over")
            except Exception:
                pass
    if not args.headless:
        print("\n" + "\n".join(demo.lines[-20:]))  # below the last screen's last line
    return code


if __name__ == "__main__":
    sys.exit(main())
