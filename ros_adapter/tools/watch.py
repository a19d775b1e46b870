"""attention-watch: the live attention tree of a running node, in a terminal.

It subscribes to the node's latched snapshot topic (``/overtAttention/tree``, a JSON
``std_msgs/String``), so it works locally or from any machine on the same master, and
redraws on every snapshot: statuses coloured, feedback messages, mode, target and the
age of each input. ``--once`` prints one snapshot and exits (for scripts and tests).
"""

from __future__ import annotations

import argparse
import json
import sys
import threading
from typing import Any

from trees.render import render

TREE_TOPIC = "/overtAttention/tree"
CLEAR = "\033[H\033[2J"


def main(argv: list[str] | None = None) -> int:
    import rospy
    from std_msgs.msg import String

    args_in = rospy.myargv(sys.argv if argv is None else argv)[1:]
    parser = argparse.ArgumentParser(prog="attention-watch", description=__doc__.splitlines()[0])
    parser.add_argument("--topic", default=TREE_TOPIC, help="snapshot topic")
    parser.add_argument("--once", action="store_true", help="print one snapshot and exit")
    parser.add_argument("--no-colour", action="store_true", help="plain text")
    parser.add_argument(
        "--timeout", type=float, default=10.0, help="with --once: seconds to wait for a snapshot"
    )
    args = parser.parse_args(args_in)
    colour = not args.no_colour and sys.stdout.isatty()
    rospy.init_node("attention_watch", anonymous=True, disable_signals=True)
    done = threading.Event()

    def show(msg: Any) -> None:
        try:
            snap = json.loads(msg.data)
        except ValueError:
            print("attention-watch: a snapshot that is not JSON was skipped", file=sys.stderr)
            return
        text = render(snap, colour=colour)
        if args.once:
            print(text, flush=True)
            done.set()
        else:
            print((CLEAR if colour else "\n") + text, flush=True)

    rospy.Subscriber(args.topic, String, show, queue_size=1)
    try:
        if args.once:
            if not done.wait(args.timeout):
                print(
                    f"attention-watch: no snapshot on {args.topic} within {args.timeout:.0f} s",
                    file=sys.stderr,
                )
                return 1
            return 0
        while not done.wait(0.5):
            if rospy.is_shutdown():
                break
    except KeyboardInterrupt:
        pass
    finally:
        rospy.signal_shutdown("watcher done")
    return 0


if __name__ == "__main__":
    sys.exit(main())
