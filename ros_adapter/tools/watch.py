"""attention-watch: the live attention tree of a running node, in a terminal.

It subscribes to the node's latched snapshot topic (``/overtAttention/tree``, a JSON
``std_msgs/String``), so it works locally or from any machine on the same master, and
redraws on every snapshot: statuses coloured, feedback messages, mode, target and the
age of each input. ``--once`` prints one snapshot and exits (for scripts and tests).

In a terminal, every redraw fits the terminal's size at that moment: the header stays
at the top, a long sequence shows its current step with the steps done and to come
folded into a line each (``--full`` shows every step), finished subtrees fold when the
tree is still too tall, and what does not fit is cut with a last "… N more lines".
Output to a pipe or file is not cut unless ``--width`` or ``--height`` is given.
"""

from __future__ import annotations

import argparse
import json
import sys
import threading
from typing import Any

from trees.render import render

from .terminal import view_size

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
        "--full", action="store_true", help="every step of a long sequence, none folded"
    )
    parser.add_argument(
        "--width", type=int, default=None, help="columns to fit (default: the terminal's)"
    )
    parser.add_argument(
        "--height", type=int, default=None, help="lines to fit (default: the terminal's)"
    )
    parser.add_argument(
        "--timeout", type=float, default=10.0, help="with --once: seconds to wait for a snapshot"
    )
    args = parser.parse_args(args_in)
    tty = sys.stdout.isatty()
    colour = not args.no_colour and tty
    rospy.init_node("attention_watch", anonymous=True, disable_signals=True)
    done = threading.Event()

    def show(msg: Any) -> None:
        try:
            snap = json.loads(msg.data)
        except ValueError:
            print("attention-watch: a snapshot that is not JSON was skipped", file=sys.stderr)
            return
        width, height = view_size(args.width, args.height, tty)
        if args.once and tty and args.height is None:
            height = None if height is None else height - 1  # the shell's prompt comes next
        text = render(snap, colour=colour, full=args.full, width=width, height=height)
        if args.once:
            print(text, flush=True)
            done.set()
        elif tty:
            # no newline after the last line: one would scroll the header off a full screen
            print(CLEAR + text, end="", flush=True)
        else:
            print("\n" + text, flush=True)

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
