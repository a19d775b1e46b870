"""Attention quality in the built-in simulator: does the robot behave like a person would?

Run as ``.venv/bin/python benchmarks/quality.py [--seeds N] [--quick] [--out DIR]``.

It starts a ROS master of its own on a free port and, for each run (a scenario, a mode
and a seed), the attention node (``attention-node _platform:=simulator``) and then the
simulator (``attention-sim --scenario ... --seed N``), asks for the mode through
``/overtAttention/set_mode``, and records the simulator's ground truth (10 Hz),
``/joint_states`` (50 Hz) and ``/overtAttention/mode``. Each run is measured under an
exclusive lock on ``/tmp/attention-bench.lock`` (other benchmarks on this machine take
it too), held from the node's start to the end of the recording. Every process it
starts is stopped when it ends, fails, or gets SIGTERM, SIGINT or SIGHUP (a ``timeout``,
Ctrl-C, a closed terminal: ``ros_adapter.tools.launcher``); it prints its master's URI early.

Runs (seeds 1..N each):

- ``social_three``: scenarios/three_talking.yaml, 24 s: three people taking turns;
  orienting to a voice, time on faces, share per person, dwell times;
- ``social_side``: scenarios/voice_side.yaml, 22 s: voices from outside the view;
  with social_three, the gaze shifts onto faces (reversals, settled aim);
- ``social_walker``: scenarios/walker.yaml, 20 s: one person walking across and back
  (pursuit lag);
- ``scan``: scenarios/scan_face_appears.yaml, 52 s: an empty room for 34 s (directions,
  revisits), then two people appear one after the other (time to fixate each);
- ``seek_found``: scenarios/behind.yaml: someone silent behind the robot, looking at it;
- ``seek_none``: scenarios/nobody.yaml: nobody there, the failure must be reported;
- ``location``: scenarios/nobody.yaml, four points (one behind the robot), then four
  points published on ``/overtAttention/look_at``, two in ``odom`` and two in
  ``base_link`` (the base has turned by then, so the frames differ);
- ``engaged_full``: scenarios/engaged_two_talking.yaml, 20 s, ``_engagementMode:=full``:
  a silent person close ahead, two farther off talking in turn (time on the engaged
  person);
- ``engaged_semi``: the same, 24 s, ``_engagementMode:=semi`` (a glance at each new
  voice and the return);
- ``social_three_orient``, ``social_side_orient``: social_three and social_side with
  ``_voiceOutsideView:=orient`` (orienting, unanswered voices, time on faces);
- ``scan_motion``: scenarios/two_discs.yaml, 40 s, scanning, with the node's tree
  snapshots: two discs that start to move in turn (time to look at each start; goals
  chosen on motion that was not there).
- the mismatch matrix (seed 1 only; ``--no-mismatch`` leaves it out): social_three,
  social_walker and scan again with the node at its defaults and the world differing
  from its model one way at a time (:data:`MISMATCHES`: true face latency 0 and 0.3 s,
  field of view -10 % and +10 %, radial distortion k1 = 0.1 and -0.1, frames stamped
  60 ms late, true sound latency 0 and 0.25 s); the worst time on a face, pursuit lag
  and scanning revisits over it;
- ``fault_abort``, ``fault_vanish``, ``fault_reject`` (seed 1 only, with the matrix):
  scenarios/fault_person_moves.yaml, 18 s, social: the head's server aborts every goal,
  vanishes, or rejects every goal for 5 s while the person moves 24 deg; the time until
  the gaze is on them again, and goals planned from where the head was not.

The metrics and their definitions are in ``attention_bt/metrics/`` and
``docs/metrics.md``. Prints a table (each metric against its target, by how much it
misses), writes plots to ``--out`` (default docs/img; build/quality-img for a
``--quick`` or ``--only`` run), then ONE JSON object as the
last line. ``--quick`` is a ~90 s run for the test suite (one seed, short runs, a
short seeking dwell); ``--from-traces FILE`` recomputes everything from traces saved
with ``--save-traces FILE`` without ROS.
"""

from __future__ import annotations

import argparse
import contextlib
import gzip
import json
import math
import os
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from attention_bt.metrics import (
    Summary,
    Trace,
    format_table,
    summarise,
    truth_offset,
)
from attention_bt.metrics.faults import FaultRecovery, fault_recovery
from attention_bt.metrics.summary import Row
from ros_adapter.tools.bench_lock import LOCK_PATH, bench_lock
from ros_adapter.tools.launcher import Launcher, Stopped, wait_for

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
SCENARIOS = REPO / "scenarios"
LOOK_AT_TOPIC = "/overtAttention/look_at"
HEAD_GOAL_TOPIC = "/pepper_dcm/Head_controller/follow_joint_trajectory/goal"

LOCATION_POINTS: tuple[tuple[float, float, float], ...] = (
    (1.5, 1.0, 0.8),  # ahead-left, table height (the demo's point)
    (2.0, -0.6, 1.6),  # ahead-right, face height
    (1.2, 0.2, 0.4),  # ahead, low
    (-1.0, 1.5, 1.2),  # behind-left: the base turns first
)

LOOK_AT_POINTS: tuple[tuple[str, tuple[float, float, float]], ...] = (
    # after LOCATION_POINTS the base faces the last one, 124 deg left of odom's x axis;
    # every point here is within the head's reach from there (no base turn)
    ("odom", (-1.5, 2.0, 1.0)),  # 3 deg left of the base's heading, 2.5 m
    ("base_link", (2.0, 0.6, 1.2)),  # ahead-left, as high as a face
    ("odom", (-2.0, 0.5, 1.5)),  # 42 deg left of the base's heading
    ("base_link", (1.4, -0.8, 0.7)),  # ahead-right, low
)
ENGAGED_FULL = ("_engagementMode:=full",)
ENGAGED_SEMI = ("_engagementMode:=semi",)
ORIENT_POLICY = ("_voiceOutsideView:=orient",)
MATRIX_BASES = ("social_three", "social_walker", "scan")
MISMATCHES: tuple[tuple[str, tuple[str, ...], tuple[str, ...]], ...] = (
    ("latency0", ("face_latency_s=0.0",), MATRIX_BASES),
    ("latency0.3", ("face_latency_s=0.3",), MATRIX_BASES),
    ("fov-10", ("fov_scale=0.9",), MATRIX_BASES),
    ("fov+10", ("fov_scale=1.1",), MATRIX_BASES),
    ("k1", ("distortion_k1=0.1",), MATRIX_BASES),
    ("k1-", ("distortion_k1=-0.1",), ("social_three", "scan")),
    ("stamp60", ("frame_stamp_error_s=0.06",), ("social_three", "scan")),
    ("sound0", ("sound_latency_s=0.0",), ("social_three",)),
    ("sound0.25", ("sound_latency_s=0.25",), ("social_three",)),
)
"""How the world differs from the node's model in the mismatch matrix, and the runs
each difference is tried on: one way at a time (the matched setting is the main runs),
the simulator's ``--realism`` overrides. The camera's stamps and lens matter where
frames or faces are read (not to a walker alone, whose lag the face latency sets);
the sound latency only where someone speaks (social_three)."""
FAULTS = ("abort", "vanish", "reject")


@dataclass(frozen=True)
class Run:
    """One measured run: the scenario, the mode, how long, which metrics it feeds."""

    name: str
    mode: str
    scenario: str
    seconds: float
    roles: tuple[str, ...]
    node_params: tuple[str, ...] = ()
    points: tuple[tuple[float, float, float], ...] = ()
    look_at: tuple[tuple[str, tuple[float, float, float]], ...] = ()  # (frame, point), after
    hold_s: float = 4.0
    until_outcome: bool = False
    scan_until_appear: bool = False
    tree: bool = False  # record the node's tree snapshots (/overtAttention/tree)
    world: tuple[str, ...] = ()  # the simulator's realism overrides (--realism KEY=VALUE)
    seeds: int | None = None  # at most this many seeds (the matrix and faults: one)


def mismatch_runs(main: Sequence[Run]) -> list[Run]:
    """The mismatch matrix and the fault runs (seed 1 each)."""
    runs = []
    for base in main:
        for label, world, bases in MISMATCHES:
            if base.name not in bases:
                continue
            runs.append(
                replace(
                    base,
                    name=f"{base.name}@{label}",
                    roles=(*base.roles, "mismatch"),
                    world=world,
                    seeds=1,
                )
            )
    for fault in FAULTS:
        window = (f"head_fault={fault}", "head_fault_start_s=6", "head_fault_duration_s=5")
        runs.append(
            Run(
                f"fault_{fault}",
                "social",
                "fault_person_moves.yaml",
                18.0,
                ("fault",),
                world=window,
                seeds=1,
            )
        )
    return runs


def plan(quick: bool, mismatch: bool = True) -> list[Run]:
    if not quick:
        main = _full()
        return main + (mismatch_runs(main) if mismatch else [])
    return _quick()


def _full() -> list[Run]:
    """The full benchmark's runs at the matched setting (the world as the node's model)."""
    return [
        Run(
            "social_three",
            "social",
            "three_talking.yaml",
            24.0,
            ("orient", "social", "persons", "shifts"),
        ),
        Run("social_side", "social", "voice_side.yaml", 22.0, ("orient", "social", "shifts")),
        Run("social_walker", "social", "walker.yaml", 20.0, ("pursuit",)),
        Run(
            "scan",
            "scanning",
            "scan_face_appears.yaml",
            52.0,
            ("scan", "face_appears"),
            scan_until_appear=True,
        ),
        Run("seek_found", "seeking", "behind.yaml", 100.0, ("seek_found",), until_outcome=True),
        Run("seek_none", "seeking", "nobody.yaml", 100.0, ("seek_none",), until_outcome=True),
        Run(
            "location",
            "location",
            "nobody.yaml",
            0.0,
            ("location", "look_at"),
            points=LOCATION_POINTS,
            look_at=LOOK_AT_POINTS,
            hold_s=3.0,
        ),
        Run(
            "engaged_full",
            "social",
            "engaged_two_talking.yaml",
            20.0,
            ("engaged_full",),
            node_params=ENGAGED_FULL,
        ),
        Run(
            "engaged_semi",
            "social",
            "engaged_two_talking.yaml",
            24.0,
            ("glances",),
            node_params=ENGAGED_SEMI,
        ),
        Run(
            "social_three_orient",
            "social",
            "three_talking.yaml",
            24.0,
            ("orient_policy",),
            node_params=ORIENT_POLICY,
        ),
        Run(
            "social_side_orient",
            "social",
            "voice_side.yaml",
            22.0,
            ("orient_policy",),
            node_params=ORIENT_POLICY,
        ),
        Run("scan_motion", "scanning", "two_discs.yaml", 40.0, ("motion",), tree=True),
    ]


def _quick() -> list[Run]:
    # Quick: one short run of each kind, for tests/ros/test_quality_short.py (the walker
    # for 6 s: one crossing and a turn, about 15 s with the node's start). The seek
    # runs use a short dwell (_seekingDwellTime:=0.6 instead of 1.5 s at each head
    # angle): the search is the same sequence of poses and base turns, only faster, so
    # "found when someone looks" and "failure reported when nobody is there" hold alike.
    # The location run ends with one look_at point in base_link (3 s more); the
    # engagement, orient-policy and motion runs are the full benchmark's.
    short_seek = ("_seekingDwellTime:=0.6",)
    return [
        Run(
            "social_three",
            "social",
            "three_talking.yaml",
            10.0,
            ("orient", "social", "persons", "shifts"),
        ),
        Run("social_walker", "social", "walker.yaml", 6.0, ("pursuit",)),
        Run(
            "seek_found",
            "seeking",
            "behind.yaml",
            40.0,
            ("seek_found",),
            node_params=short_seek,
            until_outcome=True,
        ),
        Run(
            "seek_none",
            "seeking",
            "nobody.yaml",
            50.0,
            ("seek_none",),
            node_params=short_seek,
            until_outcome=True,
        ),
        Run(
            "location",
            "location",
            "nobody.yaml",
            0.0,
            ("location", "look_at"),
            points=LOCATION_POINTS[:2],
            look_at=LOOK_AT_POINTS[1:2],
            hold_s=3.0,
        ),
    ]


# ----------------------------------------------------------------------------------
# Processes
# ----------------------------------------------------------------------------------


# ----------------------------------------------------------------------------------
# Recording
# ----------------------------------------------------------------------------------


class Recorder:
    """This process's rospy node: ground truth, joint states and status, timestamped."""

    def __init__(self, tree: bool = False) -> None:
        import rospy
        from control_msgs.msg import FollowJointTrajectoryActionGoal
        from cssr_system.msg import Status
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PointStamped
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String

        rospy.init_node("attention_quality", anonymous=True, disable_signals=True)
        self.lock = threading.Lock()
        self.reset()
        rospy.Subscriber("/attention_sim/ground_truth", String, self._truth, queue_size=200)
        rospy.Subscriber("/joint_states", JointState, self._joints, queue_size=500)
        rospy.Subscriber("/overtAttention/mode", Status, self._status, queue_size=500)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self._diagnostics, queue_size=50)
        if tree:
            rospy.Subscriber("/overtAttention/tree", String, self._tree, queue_size=50)
        rospy.Subscriber(
            HEAD_GOAL_TOPIC, FollowJointTrajectoryActionGoal, self._goal, queue_size=200
        )
        self.look_at_pub = rospy.Publisher(LOOK_AT_TOPIC, PointStamped, queue_size=10)

    @staticmethod
    def forget_node_params() -> None:
        """Delete the node's private parameters from the master: a node started with
        ``_key:=value`` leaves them there, and so does its dynamic_reconfigure server
        (every tunable key), and the next run's node would start with them (a run
        "with node defaults" after an ``_engagementMode:=semi`` run was semi-engaged)."""
        import rospy

        with contextlib.suppress(KeyError):
            rospy.delete_param("/overtAttention")

    def reset(self) -> None:
        with self.lock:
            self.truth: list[tuple[float, dict[str, Any]]] = []
            self.joints: list[tuple[float, ...]] = []
            self.status: list[tuple[float, str, int]] = []
            self.tree: list[tuple[float, dict[str, Any]]] = []
            self.goals: list[tuple[float, float, float]] = []
            self.face_latency = "no report"  # the node's /diagnostics status of that name

    def _tree(self, msg: Any) -> None:
        now = time.time()
        snap = json.loads(msg.data)
        with self.lock:
            self.tree.append((now, snap))

    def _goal(self, msg: Any) -> None:
        now = time.time()
        traj = msg.goal.trajectory
        try:
            last = traj.points[-1].positions
            names = list(traj.joint_names)
            yaw, pitch = float(last[names.index("HeadYaw")]), float(last[names.index("HeadPitch")])
        except (ValueError, IndexError):
            return
        with self.lock:
            self.goals.append((now, yaw, pitch))

    def _truth(self, msg: Any) -> None:
        now = time.time()
        record = json.loads(msg.data)
        with self.lock:
            self.truth.append((now, record))

    def _joints(self, msg: Any) -> None:
        try:
            iy, ip = list(msg.name).index("HeadYaw"), list(msg.name).index("HeadPitch")
            sample: tuple[float, ...] = (
                msg.header.stamp.to_sec(),
                float(msg.position[iy]),
                float(msg.position[ip]),
            )
            if len(msg.velocity) == len(msg.name):
                sample += (float(msg.velocity[iy]), float(msg.velocity[ip]))
        except (ValueError, IndexError):
            return
        with self.lock:
            self.joints.append(sample)

    def _diagnostics(self, msg: Any) -> None:
        for status in msg.status:
            if status.name.endswith("face latency"):
                with self.lock:
                    self.face_latency = str(status.message)

    def _status(self, msg: Any) -> None:
        with self.lock:
            self.status.append((time.time(), str(msg.state), int(msg.value)))

    def latest_status(self) -> tuple[float, str, int] | None:
        with self.lock:
            return self.status[-1] if self.status else None

    def has_truth(self) -> bool:
        with self.lock:
            return bool(self.truth)

    def look_at(
        self, frame: str, point: tuple[float, float, float]
    ) -> tuple[float, tuple[float, float, float]]:
        """Publish ``point`` in ``frame`` (``odom`` or ``base_link``) on the look_at
        topic, stamped 0 (the newest transform); the wall time just before, and the point
        in ``odom`` (the simulator's world frame), from the newest ground-truth base pose
        for ``base_link``."""
        import rospy
        from geometry_msgs.msg import Point, PointStamped

        wait_for(
            "the node's look_at subscriber", lambda: self.look_at_pub.get_num_connections(), 10.0
        )
        with self.lock:
            base = self.truth[-1][1]["base"]
        if frame == "odom":
            world = point
        elif frame == "base_link":
            th = math.radians(base["theta_deg"])
            c, s = math.cos(th), math.sin(th)
            x, y, z = point
            world = (base["x"] + c * x - s * y, base["y"] + s * x + c * y, z)
        else:
            raise ValueError(f"look_at: frame {frame!r} is not odom or base_link")
        msg = PointStamped(point=Point(*point))
        msg.header.frame_id = frame
        msg.header.stamp = rospy.Time(0)
        sent = time.time()
        self.look_at_pub.publish(msg)
        return sent, world


def set_mode(mode: str, point: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> float:
    import rospy
    from cssr_system.srv import setMode

    rospy.wait_for_service("/overtAttention/set_mode", timeout=30)
    sent = time.time()
    reply = rospy.ServiceProxy("/overtAttention/set_mode", setMode)(mode, *point)
    if int(reply.mode_set_success) != 1:
        raise RuntimeError(f"the node refused mode {mode} {point}")
    return sent


def _wait(what: str, ok: Any, timeout: float, procs: Sequence[subprocess.Popen[str]]) -> None:
    """Wait for ``ok()``, but fail at once if one of ``procs`` exits meanwhile."""

    def probe() -> bool:
        for p in procs:
            if p.poll() is not None:
                raise RuntimeError(f"{what}: a process exited with {p.returncode} (see its log)")
        return bool(ok())

    wait_for(what, probe, timeout)


def scripted(
    scenario_file: Path, offset: float, duration: float
) -> tuple[dict[str, list[tuple[float, float]]], dict[str, float]]:
    """Speech intervals and appearance times of the scenario's people, in wall time
    (simulator time + ``offset``), over the first ``duration`` seconds."""
    from attention_bt.sim.world import load_scenario

    sc = load_scenario(scenario_file)
    period = sc.repeat or math.inf
    cycles = 1 if not math.isfinite(period) else int(duration // period) + 2
    speech: dict[str, list[tuple[float, float]]] = {}
    appear: dict[str, float] = {}
    for p in sc.people:
        for k in range(cycles):
            base = 0.0 if not math.isfinite(period) else k * period
            for s, e in p.speaks:
                s2, e2 = max(s, p.appear), min(e, p.leave, period)
                if s2 < e2 and base + s2 <= duration:
                    speech.setdefault(p.id, []).append((base + s2 + offset, base + e2 + offset))
        if p.appear > 0.0:
            appear[p.id] = p.appear + offset
    return speech, appear


def measure(run: Run, seed: int, rec: Recorder, launcher: Launcher, lock: bool) -> Trace:
    """One run, from the node's start to its stop; the lock is held throughout."""
    scenario = SCENARIOS / run.scenario
    with bench_lock(lock):
        rec.reset()
        rec.forget_node_params()  # each run's node starts from its own parameters only
        node = launcher.start(
            [str(BIN / "attention-node"), "_platform:=simulator", *run.node_params],
            log=f"{run.name}-{seed}-node",
        )
        sim = None
        try:
            _wait("the node's status", lambda: rec.latest_status() is not None, 30.0, [node])
            realism = [a for kv in run.world for a in ("--realism", kv)]
            sim = launcher.start(
                [
                    str(BIN / "attention-sim"),
                    "--scenario",
                    str(scenario),
                    "--seed",
                    str(seed),
                    *realism,
                ],
                log=f"{run.name}-{seed}-sim",
            )
            _wait("the simulator's ground truth", rec.has_truth, 30.0, [node, sim])
            requests: list[tuple[float, str, tuple[float, float, float]]] = []
            if run.points or run.look_at:
                for point in run.points:
                    requests.append((set_mode("location", point), "location", point))
                    # behind the robot: the base turns first (124 deg, ~3.5 s)
                    time.sleep(run.hold_s + (3.5 if point[0] < 0 else 0.0))
                for frame, point in run.look_at:
                    sent, world = rec.look_at(frame, point)
                    requests.append((sent, "look_at", world))
                    time.sleep(run.hold_s)
            else:
                requests.append((set_mode(run.mode), run.mode, (0.0, 0.0, 0.0)))
                end = requests[0][0] + run.seconds
                done_at: float | None = None
                while time.time() < end:
                    st = rec.latest_status()
                    if run.until_outcome and st and st[1] == "seeking" and st[2] in (2, 3):
                        done_at = done_at or time.time()
                        if time.time() > done_at + 1.0:
                            break
                    time.sleep(0.05)
            stop = time.time()
            with rec.lock:
                truth = list(rec.truth)
                joints = list(rec.joints)
                status = list(rec.status)
                tree = list(rec.tree)
                goals = list(rec.goals)
        finally:
            launcher.stop(node)
            if sim is not None:
                launcher.stop(sim)
    start = requests[0][0]
    offset = truth_offset([w for w, _ in truth], [r["t"] for _, r in truth])
    records = []
    for _, r in truth:
        r["wall"] = r["t"] + offset
        records.append(r)
    speech, appear = scripted(scenario, offset, stop - offset)
    window = None
    if run.scan_until_appear:
        window = (start, min(appear.values()) if appear else stop)
    return Trace(
        name=f"{run.name}/seed{seed}",
        scenario=run.scenario,
        mode=run.mode,
        seed=seed,
        start=start,
        end=stop,
        roles=run.roles,
        truth=[r for r in records if start - 1.0 <= r["wall"] <= stop],
        joints=[j for j in joints if start - 1.0 <= j[0] <= stop],
        status=[s for s in status if s[0] >= start - 1.0],
        requests=requests,
        speech=speech,
        appear=appear,
        window=window,
        tree=[s for s in tree if s[0] >= start - 1.0] if run.tree else [],
        goals=[g for g in goals if start - 1.0 <= g[0] <= stop],
        node_params=run.node_params,
        world=run.world,
    )


def record_all(runs: Sequence[Run], seeds: Sequence[int], lock: bool, log_dir: Path) -> list[Trace]:
    """Every run on a master of our own; whatever ends it (the last run, an error,
    SIGTERM, SIGINT or SIGHUP), the master, the node and the simulator are stopped."""
    traces: list[Trace] = []
    with Launcher.private(log_dir) as launcher:
        launcher.start_master()
        print(f"# ROS master at {launcher.uri}", file=sys.stderr, flush=True)
        for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_LOG_DIR"):
            os.environ[k] = launcher.env[k]
        try:
            rec = Recorder(any(run.tree for run in runs))
            for seed in seeds:
                for run in runs:
                    if run.seeds is not None and seed > run.seeds:
                        continue
                    t0 = time.monotonic()
                    trace = measure(run, seed, rec, launcher, lock)
                    traces.append(trace)
                    print(
                        f"# {trace.name}: {len(trace.truth)} truth, {len(trace.joints)} joint "
                        f"samples, {time.monotonic() - t0:.0f} s; face latency at the end: "
                        f"{rec.face_latency}",
                        file=sys.stderr,
                        flush=True,
                    )
        finally:
            with contextlib.suppress(Exception):
                import rospy

                rospy.signal_shutdown("quality benchmark done")
    return traces


# ----------------------------------------------------------------------------------
# The world unlike the model: the mismatch matrix and the head faults
# ----------------------------------------------------------------------------------

MISMATCH_HOLD_MIN = 0.90
MISMATCH_LAG_MAX_DEG = 5.0
FAULT_RECOVERY_MAX_S = 3.0


def robustness(
    traces: Sequence[Trace], params: dict[str, float]
) -> tuple[list[Row], dict[str, float | int | None]]:
    """The worst figures over the mismatch matrix (each condition's runs summarised on
    their own) and over the fault runs, as report rows and JSON keys."""
    groups: dict[str, list[Trace]] = {}
    for tr in traces:
        if "mismatch" in tr.roles:
            groups.setdefault(tr.name.split("/")[0], []).append(tr)
    holds: dict[str, float] = {}
    lags: dict[str, float] = {}
    revisits: dict[str, float] = {}
    for name, group in groups.items():
        figures = summarise(group, **params).json
        for key, into in (
            ("social_on_face_share", holds),
            ("pursuit_lag_deg", lags),
            ("scan_revisits", revisits),
        ):
            value = figures.get(key)
            if value is not None and ("social" in name or "scan" in name):
                into[name] = float(value)
    faults = {tr.name.split("/")[0]: fault_recovery(tr) for tr in traces if "fault" in tr.roles}
    recoveries = [f.recovery_s for f in faults.values()]
    recovery_max = (
        None
        if not recoveries
        else (math.inf if None in recoveries else max(r for r in recoveries if r is not None))
    )
    stale = sum(f.stale_goals for f in faults.values()) if faults else None

    def worst(values: dict[str, float], low: bool) -> tuple[float | None, str]:
        if not values:
            return None, ""
        name = (min if low else max)(values, key=lambda k: values[k])
        return values[name], ", ".join(f"{k} {v:.3g}" for k, v in sorted(values.items()))

    hold, hold_detail = worst(holds, low=True)
    lag, lag_detail = worst(lags, low=False)
    rev, rev_detail = worst(revisits, low=False)
    rows = []

    def row(
        key: str,
        label: str,
        value: float | None,
        unit: str,
        target: str,
        ok: bool | None,
        detail: str,
    ) -> None:
        miss = "" if ok in (None, True) or value is None else f"{value:.3g}"
        rows.append(
            Row(key, label, value, unit, target, None if value is None else ok, miss, detail)
        )

    row(
        "mismatch_hold_min",
        "mismatch: worst social time on a face",
        hold,
        "",
        f">= {MISMATCH_HOLD_MIN}",
        hold is not None and hold >= MISMATCH_HOLD_MIN,
        hold_detail,
    )
    row(
        "mismatch_scan_revisits_max",
        "mismatch: most scanning revisits",
        rev,
        "",
        "0",
        rev is not None and rev == 0,
        rev_detail,
    )
    row(
        "mismatch_pursuit_lag_deg_max",
        "mismatch: worst pursuit lag (median)",
        lag,
        "deg",
        f"<= {MISMATCH_LAG_MAX_DEG:g}",
        lag is not None and lag <= MISMATCH_LAG_MAX_DEG,
        lag_detail,
    )

    def told(f: FaultRecovery) -> str:
        back = "never" if f.recovery_s is None else f"{f.recovery_s:.1f} s"
        return f"{back} ({f.stale_goals} stale)"

    detail = ", ".join(f"{k} {told(f)}" for k, f in sorted(faults.items()))
    row(
        "fault_recovery_s_max",
        "fault: longest time to the face again",
        recovery_max,
        "s",
        f"<= {FAULT_RECOVERY_MAX_S:g}",
        recovery_max is not None and recovery_max <= FAULT_RECOVERY_MAX_S,
        detail,
    )
    row(
        "fault_plan_from_stale",
        "fault: goals planned from a stale pose",
        None if stale is None else float(stale),
        "",
        "0",
        stale == 0,
        detail,
    )
    figures_out: dict[str, float | int | None] = {
        "mismatch_hold_min": hold,
        "mismatch_scan_revisits_max": None if rev is None else int(rev),
        "mismatch_pursuit_lag_deg_max": lag,
        "fault_recovery_s_max": recovery_max,
        "fault_plan_from_stale": stale,
    }
    return rows, figures_out


# ----------------------------------------------------------------------------------
# Plots
# ----------------------------------------------------------------------------------


def plots(traces: Sequence[Trace], summary: Summary, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from attention_bt.metrics import dense_view

    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]

    # 1. head (camera) yaw over time, with speech and people's bearings
    shown = []
    for name in ("social_three", "social_side", "scan", "seek_found"):
        tr = next((t for t in traces if t.name.startswith(name + "/")), None)
        if tr is not None:
            shown.append(tr)
    if shown:
        fig, axes = plt.subplots(len(shown), 1, figsize=(10, 2.6 * len(shown)), squeeze=False)
        for ax, tr in zip(axes[:, 0], shown, strict=True):
            d = dense_view(tr)
            ids = sorted({str(p["id"]) for r in tr.truth for p in r.get("people", [])})
            col = {pid: colours[i % len(colours)] for i, pid in enumerate(ids)}
            for pid, intervals in tr.speech.items():
                for s, e in intervals:
                    if e < tr.start or s > tr.end:
                        continue
                    ax.axvspan(s - tr.start, e - tr.start, color=col.get(pid, "grey"), alpha=0.15)
            for pid in ids:
                ts, bs = [], []
                for r in tr.truth:
                    for p in r.get("people", []):
                        if str(p["id"]) == pid:
                            ts.append(r["wall"] - tr.start)
                            b = r["base"]["theta_deg"] + p["base_bearing_deg"]
                            bs.append((b + 180.0) % 360.0 - 180.0)
                ax.plot(ts, bs, ".", ms=2, color=col[pid], label=f"person {pid} bearing")
            yaw = d.world_yaw_deg.copy()
            yaw[1:][np.abs(np.diff(yaw)) > 180.0] = np.nan  # no line across +-180
            ax.plot(d.t - tr.start, yaw, "k-", lw=1.0, label="camera world yaw")
            ax.set_xlim(0, tr.end - tr.start)
            ax.set_ylabel("yaw (deg)")
            ax.set_title(f"{tr.name} ({tr.mode}, {tr.scenario}); shaded: speech", fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="upper right")
        axes[-1, 0].set_xlabel("time since the mode request (s)")
        fig.tight_layout()
        path = out / "quality_head_yaw.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    # 2. where the camera looked: histogram of camera world yaw, per kind of run
    groups = {
        "social, three people (three_talking)": [t for t in traces if "persons" in t.roles],
        "scanning, empty room (scan_face_appears before the face)": [
            t for t in traces if "scan" in t.roles
        ],
    }
    fig, axes = plt.subplots(1, len(groups), figsize=(11, 3.4), squeeze=False)
    for ax, (title, trs) in zip(axes[0], groups.items(), strict=True):
        yaws: list[float] = []
        bearings: set[float] = set()
        for tr in trs:
            d = dense_view(tr)
            lo, hi = tr.window or (tr.start, tr.end)
            sel = (d.t >= lo + 1.0) & (d.t <= hi)
            yaws.extend(d.world_yaw_deg[sel].tolist())
            for r in tr.truth_in(lo, hi)[:1]:
                for p in r.get("people", []):
                    bearings.add(round(r["base"]["theta_deg"] + p["base_bearing_deg"], 1))
        if yaws:
            ax.hist(
                yaws,
                bins=np.arange(-90, 91, 2.5),
                color="tab:blue",
                weights=np.full(len(yaws), 1.0 / 50.0),
            )
        for b in sorted(bearings):
            ax.axvline(b, color="tab:red", ls="--", lw=1)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("camera world yaw (deg); dashed: people")
        ax.set_ylabel("seconds")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    path = out / "quality_fixations.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)

    # 3. dwell times on faces (three people) and scanning fixation durations
    from attention_bt.metrics import fixations

    fig, axes = plt.subplots(1, 2, figsize=(11, 3.2))
    dw = summary.details.get("dwells", [])
    if dw:
        people = sorted({d["person"] for d in dw})
        top = max(d["seconds"] for d in dw)
        axes[0].hist(
            [[d["seconds"] for d in dw if d["person"] == pid] for pid in people],
            bins=np.arange(0, top + 0.5, 0.25),
            stacked=True,
            color=colours[: len(people)],
            label=[f"person {pid}" for pid in people],
        )
    axes[0].axvspan(1.0, 4.0, color="grey", alpha=0.15, label="target 1-4 s (median)")
    axes[0].set_title("dwell on a face, three people", fontsize=9)
    axes[0].set_xlabel("seconds")
    axes[0].set_ylabel("dwells")
    axes[0].legend(fontsize=7)
    fx_s: list[float] = []
    for tr in traces:
        if "scan" not in tr.roles:
            continue
        d = dense_view(tr)
        lo, hi = tr.window or (tr.start, tr.end)
        sel = (d.t >= lo + 1.0) & (d.t <= hi)
        fx_s.extend(
            f.seconds for f in fixations(d.t[sel], d.world_yaw_deg[sel], d.world_pitch_deg[sel])
        )
    if fx_s:
        axes[1].hist(fx_s, bins=np.arange(0, max(fx_s) + 0.25, 0.1), color="tab:purple")
    axes[1].set_title("scanning fixation durations", fontsize=9)
    axes[1].set_xlabel("seconds")
    axes[1].set_ylabel("fixations")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    path = out / "quality_dwells.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)

    # 4. pursuit of the walker: camera yaw and the person's direction over time
    walker = next((t for t in traces if "pursuit" in t.roles), None)
    if walker is not None:
        written.append(pursuit_plot(walker, out))
    # 5. smooth retargeting: the commanded yaw velocity through a run of retargets
    written.append(retarget_plot(out))
    return written


def pursuit_plot(tr: Trace, out: Path) -> Path:
    """Camera world yaw (joint rate) and the walking person's direction seen from the
    camera (ground truth), with the off-axis angle below and the steady samples the
    pursuit lag counts marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from attention_bt.metrics import dense_view
    from attention_bt.metrics.pursuit import pursuit_samples

    d = dense_view(tr)
    out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(2, 1, figsize=(10, 5.2), sharex=True)
    ax = axes[0]
    ax.plot(d.t - tr.start, d.world_yaw_deg, "k-", lw=1.0, label="camera world yaw")
    ids = sorted({str(p["id"]) for r in tr.truth for p in r.get("people", [])})
    from attention_bt.metrics.trace import off_axis_deg

    for i, pid in enumerate(ids):
        ts, seen, off = [], [], []
        for r in tr.truth:
            for p in r.get("people", []):
                if str(p["id"]) == pid:
                    ts.append(r["wall"] - tr.start)
                    seen.append(r["camera"]["world_yaw_deg"] + p["camera_yaw_deg"])
                    off.append(off_axis_deg(p["camera_yaw_deg"], p["camera_pitch_deg"]))
        colour = ["tab:blue", "tab:orange", "tab:green"][i % 3]
        ax.plot(ts, seen, ".", ms=3, color=colour, label=f"person {pid} (from the camera)")
        axes[1].plot(ts, off, "-", lw=0.8, color=colour, label=f"person {pid}: off-axis angle")
    steady = pursuit_samples(tr)
    axes[1].plot(
        [s.t - tr.start for s in steady],
        [s.off_deg for s in steady],
        "o",
        ms=3,
        mfc="none",
        color="tab:red",
        label="counted (walking steadily)",
    )
    if steady:
        med = float(np.median([s.off_deg for s in steady]))
        axes[1].axhline(med, color="tab:red", ls="--", lw=1, label=f"median {med:.1f} deg")
    axes[1].axhline(5.0, color="grey", ls=":", lw=1, label="target 5 deg")
    ax.set_ylabel("world yaw (deg)")
    ax.set_title(f"{tr.name} ({tr.mode}, {tr.scenario}): pursuit of a walking person", fontsize=9)
    axes[1].set_ylabel("off-axis (deg)")
    axes[1].set_xlabel("time since the mode request (s)")
    for a in axes:
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc="upper right")
    axes[1].set_xlim(0, tr.end - tr.start)
    fig.tight_layout()
    path = out / "quality_pursuit.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


RETARGETS_DEG: tuple[tuple[float, float], ...] = (
    # (time s, target yaw deg): a shift to a face 30 deg left, refined twice as frames
    # taken during the move place it better; a voice 60 deg away at 0.45 s; the target
    # re-aimed 0.15 s later; then a person walking past at 29 deg/s, a new target each
    # 0.1 s face message (the node's pursuit), who turns round at 3.2 s
    (0.0, 30.0),
    (0.15, 33.0),
    (0.3, 31.5),
    (0.45, -30.0),
    (0.6, -26.0),
    *((1.2 + 0.1 * k, -26.0 + 2.9 * (k + 1)) for k in range(20)),
    *((3.2 + 0.1 * k, -26.0 + 2.9 * 20 - 2.9 * (k + 1)) for k in range(8)),
)


def retarget_commands(
    law: str, peak: float, rate_hz: float = 50.0, end_s: float = 4.6
) -> tuple[list[float], list[float], list[float]]:
    """The commanded yaw (deg) and yaw velocity (deg/s) at ``rate_hz`` through the run
    of :data:`RETARGETS_DEG`, each new target preempting the move under way (the same
    targets for both laws, the dead band applied alike): ``before``, each move from
    rest at the commanded position (``minimum_jerk``, the law before retargeting);
    ``after``, each from the commanded position, velocity and acceleration
    (``retarget(trajectory.state_at(t), target, peak)``)."""
    from attention_bt.model.config import AttentionConfig
    from attention_bt.model.geometry import HeadAngles
    from attention_bt.model.motion import MotionState, minimum_jerk, retarget

    dead_band = AttentionConfig().retarget_dead_band
    pitch = -0.2
    traj = None
    sent_at = 0.0
    sent: float | None = None
    here = HeadAngles(0.0, pitch)
    times, yaws, vels = [], [], []
    pending = list(RETARGETS_DEG)
    for k in range(round(end_s * rate_hz) + 1):
        now = k / rate_hz
        while pending and pending[0][0] <= now + 1e-9:
            _, yaw_deg = pending.pop(0)
            target = HeadAngles(math.radians(yaw_deg), pitch)
            if sent is not None and abs(target.yaw - sent) <= dead_band:
                continue
            state = MotionState.at_rest(here) if traj is None else traj.state_at(now - sent_at)
            if law == "before":
                traj = minimum_jerk(state.angles, target, peak)
            else:
                traj = retarget(state, target, peak)
            sent, sent_at = target.yaw, now
        if traj is None:
            yaw, vel = here.yaw, 0.0
        else:
            st = traj.state_at(now - sent_at)
            yaw, vel = float(st.positions[1]), float(st.velocities[1])
        times.append(now)
        yaws.append(math.degrees(yaw))
        vels.append(math.degrees(vel))
    return times, yaws, vels


def retarget_plot(out: Path) -> Path:
    """The commanded yaw and yaw velocity through :data:`RETARGETS_DEG`, before
    (every move from rest) and after (retargets from the commanded state)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from attention_bt.model.config import AttentionConfig

    peak = AttentionConfig().peak_head_velocity
    out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(2, 1, figsize=(10, 5.2), sharex=True)
    for law, colour, label in (
        ("before", "tab:red", "before: each move from rest (minimum_jerk)"),
        ("after", "tab:blue", "after: from the commanded state (retarget)"),
    ):
        t, yaw, vel = retarget_commands(law, peak)
        axes[0].plot(t, yaw, "-", lw=1.2, color=colour, label=label)
        axes[1].plot(t, vel, "-", lw=1.2, color=colour, label=label)
    axes[0].plot(
        [a for a, _ in RETARGETS_DEG],
        [b for _, b in RETARGETS_DEG],
        "k.",
        ms=5,
        label="targets (as they arrive)",
    )
    axes[0].set_ylabel("commanded yaw (deg)")
    axes[1].set_ylabel("commanded yaw velocity (deg/s)")
    axes[1].set_xlabel("time (s)")
    axes[0].set_title(
        "the same run of retargets planned with the old law and the new one (50 Hz, 200 deg/s)",
        fontsize=9,
    )
    for a in axes:
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    path = out / "quality_retarget_velocity.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------------
# main
# ----------------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--seeds", type=int, default=None, help="seeds per scenario (default 3; quick 1)"
    )
    parser.add_argument("--quick", action="store_true", help="a short run (~90 s) for the tests")
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="plot folder (default docs/img; with --quick or --only, build/quality-img)",
    )
    parser.add_argument("--no-plots", action="store_true")
    parser.add_argument(
        "--no-lock",
        action="store_true",
        help=f"do not take {LOCK_PATH} (tests; the figures are then not clean)",
    )
    parser.add_argument("--save-traces", type=Path, default=None, help="write traces (.json.gz)")
    parser.add_argument(
        "--from-traces", type=Path, default=None, help="recompute from saved traces, without ROS"
    )
    parser.add_argument("--only", action="append", default=None, help="run only this run name")
    parser.add_argument(
        "--record-tree",
        action="store_true",
        help="also record /overtAttention/tree snapshots (with --save-traces)",
    )
    parser.add_argument(
        "--no-mismatch",
        action="store_true",
        help="leave out the mismatch matrix and the fault runs (the matched runs only)",
    )
    parser.add_argument(
        "--world",
        action="append",
        default=[],
        help="a realism override for every run's simulator, e.g. face_latency_s=0.0",
    )
    parser.add_argument(
        "--node-param",
        action="append",
        default=[],
        help="extra node parameter for every run, e.g. _verboseMode:=true",
    )
    args = parser.parse_args(argv)
    seeds = list(range(1, 1 + (args.seeds or (1 if args.quick else 3))))
    started = time.monotonic()
    if args.from_traces:
        with gzip.open(args.from_traces, "rt", encoding="utf-8") as fh:
            traces = [Trace.from_dict(d) for d in json.load(fh)]
    else:
        runs = plan(args.quick, mismatch=not args.no_mismatch)
        if args.only:
            runs = [r for r in runs if r.name in args.only]
        if args.node_param:
            runs = [replace(r, node_params=(*r.node_params, *args.node_param)) for r in runs]
        if args.record_tree:
            runs = [replace(r, tree=True) for r in runs]
        if args.world:
            runs = [replace(r, world=(*r.world, *args.world)) for r in runs]
        log_dir = Path(tempfile.mkdtemp(prefix="attention-quality-"))
        print(f"# logs in {log_dir}", file=sys.stderr)
        try:
            traces = record_all(runs, seeds, not args.no_lock, log_dir)
        except Stopped as stop:
            print(f"# stopped by {stop}: every process it started is stopped", file=sys.stderr)
            return stop.exit_code
        if args.save_traces:
            args.save_traces.parent.mkdir(parents=True, exist_ok=True)
            with gzip.open(args.save_traces, "wt", encoding="utf-8") as fh:
                json.dump([t.to_dict() for t in traces], fh)
    from attention_bt.model.config import AttentionConfig

    cfg = AttentionConfig()
    window = (cfg.habituation_frames + cfg.ior_frames) / 10.0  # frames at the 10 Hz camera
    params = {
        "inhibition_window_s": window,
        "half_hfov_deg": math.degrees(cfg.camera_spec().hfov) / 2,
        "peak_velocity": cfg.peak_head_velocity,
    }
    matched = [t for t in traces if not {"mismatch", "fault"} & set(t.roles)]
    summary = summarise(matched, **params)
    rows, figures = robustness(traces, params)
    summary.rows.extend(rows)
    summary.json.update(figures)
    print(
        f"attention quality: {len(traces)} runs, seeds {seeds[0]}..{seeds[-1]}, "
        f"{'quick' if args.quick else 'full'}, {time.monotonic() - started:.0f} s"
    )
    runs_seen: dict[str, Trace] = {}
    for tr in traces:
        runs_seen.setdefault(tr.name.split("/")[0], tr)
    for name, tr in runs_seen.items():
        node = " ".join(tr.node_params) or "defaults"
        world = f", world {' '.join(tr.world)}" if tr.world else ""
        print(f"  {name}: {tr.mode} in {tr.scenario}, node {node}{world}")
    print(format_table(summary.rows))
    print()
    for row in summary.rows:
        if row.detail:
            print(f"- {row.label}: {row.detail}")
    if not args.no_plots:
        out = args.out
        if out is None:  # a partial run must not replace the report's plots
            partial = args.quick or args.only
            out = REPO / "build" / "quality-img" if partial else REPO / "docs" / "img"
        for path in plots(traces, summary, out):
            print(f"plot: {path}")
    print(json.dumps(summary.json))
    return 0


if __name__ == "__main__":
    sys.exit(main())
