"""Placeholder entry point: reserved in pyproject until its issue lands."""

import sys


def main() -> int:
    print("attention: this command is not built yet (see the open issues)", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
