"""The command line the code generators share (``python -m ros_adapter.codegen.msggen`` and
``python -m ros_adapter.codegen.cfggen``): ``[--out DIR] [--if-changed]``, where
``--if-changed`` does nothing when the digest written by the last run matches the
sources and what it generated is there; a failure is one line on stderr and exit 1."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path


def generator_main(
    argv: Sequence[str] | None,
    *,
    description: str,
    default_out: Path,
    digest_name: str,
    source_digest: Callable[[], str],
    generate: Callable[[Path], list[str]],
    generated: Callable[[Path], bool] = lambda out: True,
    label: str,
) -> int:
    """Parse ``argv``; unless ``--if-changed`` finds nothing to do, ``generate(out)``
    (the lines it returns are printed behind ``label``) and record the digest in
    ``out/digest_name``. ``generate`` raises RuntimeError saying what is missing."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--out", type=Path, default=default_out, help="output folder")
    parser.add_argument(
        "--if-changed", action="store_true", help="do nothing when the sources are unchanged"
    )
    args = parser.parse_args(None if argv is None else list(argv))
    out: Path = args.out.resolve()
    digest_file = out / digest_name
    digest = source_digest()
    fresh = digest_file.exists() and digest_file.read_text(encoding="utf-8") == digest
    if args.if_changed and fresh and generated(out):
        return 0
    try:
        lines = generate(out)
    except RuntimeError as err:
        print(f"{label}: {err}", file=sys.stderr)
        return 1
    out.mkdir(parents=True, exist_ok=True)
    digest_file.write_text(digest, encoding="utf-8")
    for line in lines:
        print(f"{label}: {line}")
    return 0
