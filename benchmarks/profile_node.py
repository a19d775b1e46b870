"""Where the attention node's CPU goes: the live node under py-spy, in a chosen mode.

    .venv/bin/python benchmarks/profile_node.py --mode social        # ~40 s
    .venv/bin/python benchmarks/profile_node.py --mode scanning --seconds 30

Starts a ROS master of its own, the node (``attention-node _platform:=simulator``) and
the built-in simulator on a scenario for the mode (social: three people who talk in
turn; scanning, seeking, disabled: an empty room; ``--scenario`` for another), asks
for the mode, waits ``--warmup`` seconds and records the node for ``--seconds`` with
``py-spy record --gil`` (only the samples in which a thread holds Python's GIL: the
node's Python work, not its sleeping or its waiting on sockets). Every stack is put in
one activity (``ros_adapter.tools.stacks.ACTIVITIES``: the tree's tick by mode, the input callbacks,
the publishers, rospy's own transport) and the shares are printed, as a percentage of
the samples and of one core, beside the node's CPU over the same seconds from
``/proc`` (the difference is time outside Python: the kernel, and C code that
releases the GIL). The raw stacks stay in ``build/profile-<mode>.txt`` (collapsed:
``frame;frame;... count``; e.g. for ``flamegraph.pl``). Holds the benchmark lock
(/tmp/attention-bench.lock) while it records, as the other benchmarks do.

py-spy comes from its own small venv (``build/tools-venv``, made on first use from
``scripts/profile-tools.txt``: py-spy at an exact version, with its hashes), never
from the project's; as root (ptrace). ``performance.py --py-spy`` profiles each of its
phases the same way.

Run with no ``--mode`` (as ``performance.py --node-wrapper benchmarks/profile_node.py``
does) it is instead the node itself under cProfile, main thread only (the tick loop),
writing ``$NODE_PROFILE`` (default ``build/node.prof``) when the node stops.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import sys
import time
from collections import Counter
from pathlib import Path

from ros_adapter.tools.bench_lock import bench_lock
from ros_adapter.tools.proc import cpu_seconds
from ros_adapter.tools.stacks import RATE_HZ, py_spy, record, shares, table

REPO = Path(__file__).resolve().parent.parent
BIN = REPO / ".venv" / "bin"

SCENARIOS = {
    "social": "three_talking.yaml",
    "scanning": "nobody.yaml",
    "seeking": "nobody.yaml",
    "location": "nobody.yaml",
    "disabled": "nobody.yaml",
}

# ====================================================================================
# Without --mode: the node under cProfile (performance.py --node-wrapper)
# ====================================================================================


def profiled_node() -> int:
    from ros_adapter.node.main import main as node_main

    out = Path(os.environ.get("NODE_PROFILE", REPO / "build" / "node.prof"))
    out.parent.mkdir(parents=True, exist_ok=True)
    profile = cProfile.Profile()
    profile.enable()
    try:
        return node_main()
    finally:
        profile.disable()
        profile.dump_stats(str(out))


# ====================================================================================
# With --mode: the live node under py-spy
# ====================================================================================


def report(counts: Counter[str], seconds: float, node_cpu: float, mode: str) -> None:
    total = sum(counts.values())
    print(f"\nattention node, {mode} mode, {seconds:.0f} s, py-spy --gil at {RATE_HZ} Hz")
    print(f"node CPU from /proc: {node_cpu * 100:.2f} % of one core")
    print(
        f"samples holding the GIL: {total} ({total / (RATE_HZ * seconds) * 100:.2f} % of one core)"
    )
    print()
    print("\n".join(table(counts, seconds)))


def live(args: argparse.Namespace) -> int:
    from ros_adapter.tools.launcher import Launcher, Stopped, wait_for

    py_spy()  # installed before the node starts: the first time takes a while
    scenario = REPO / "scenarios" / (args.scenario or SCENARIOS[args.mode])
    out = REPO / "build" / f"profile-{args.mode}.txt"
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        with Launcher.private() as launcher:
            launcher.start_master()
            for key in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_LOG_DIR"):
                os.environ[key] = launcher.env[key]
            node = launcher.start(
                [str(BIN / "attention-node"), "_platform:=simulator", "_initialMode:=disabled"],
                log="node",
            )
            launcher.start([str(BIN / "attention-sim"), "--scenario", str(scenario)], log="sim")
            import rospy
            from cssr_system.srv import setMode

            rospy.init_node("attention_profile", anonymous=True, disable_signals=True)
            rospy.wait_for_service("/overtAttention/set_mode", timeout=30)
            point = (2.0, 0.5, 1.2) if args.mode == "location" else (0.0, 0.0, 0.0)
            reply = rospy.ServiceProxy("/overtAttention/set_mode", setMode)(args.mode, *point)
            if int(reply.mode_set_success) != 1:
                raise RuntimeError(f"the node refused mode {args.mode}")
            time.sleep(args.warmup)
            with bench_lock(not args.no_lock):
                cpu0, t0 = cpu_seconds(node.pid), time.monotonic()
                if record(node.pid, args.seconds, out).wait() != 0:
                    raise RuntimeError("py-spy failed (ptrace not allowed? run as root)")
                cpu1, t1 = cpu_seconds(node.pid), time.monotonic()
            wait_for("the node", lambda: node.poll() is None, 1.0)
            rospy.signal_shutdown("profile done")  # the launcher stops the node and sim
    except Stopped as stop:
        print(f"stopped by {stop}: every process it started is stopped", file=sys.stderr)
        return stop.exit_code
    report(shares(out.read_text()), args.seconds, (cpu1 - cpu0) / (t1 - t0), args.mode)
    print(f"\nraw stacks: {out.relative_to(REPO)}")
    return 0


def main() -> int:
    if "--mode" not in sys.argv and not any(a.startswith("--mode=") for a in sys.argv):
        return profiled_node()  # the node's own arguments follow (performance.py)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", choices=sorted(SCENARIOS), required=True)
    parser.add_argument("--scenario", help="a file in scenarios/ (default: one per mode)")
    parser.add_argument("--seconds", type=float, default=30.0, help="recorded (default 30)")
    parser.add_argument("--warmup", type=float, default=5.0, help="before recording")
    parser.add_argument("--no-lock", action="store_true", help="do not take the bench lock")
    return live(parser.parse_args())


if __name__ == "__main__":
    sys.exit(main())
