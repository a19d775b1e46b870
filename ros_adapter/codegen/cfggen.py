"""Generate the node's dynamic_reconfigure Config module from ``config/Attention.cfg``.

catkin runs a package's ``.cfg`` scripts at build time; without catkin this module does
it at set-up time (``scripts/setup.sh``), as :mod:`ros_adapter.codegen.msggen` does for the
message types. The ``.cfg`` is run as dynamic_reconfigure expects, with its four
arguments: the templates' root (``/usr/share/dynamic_reconfigure``, from Debian's
``libdynamic-reconfigure-config-init-mutex-dev``), a binary and a C++ folder (temporary:
the docs and the C++ header are not needed) and the Python folder. The result is
importable as ``attention_cfg.cfg.AttentionConfig`` from ``.venv/ros/python``, the folder
the generated message types live in (on the venv's path through a ``.pth`` file, and on
``PYTHONPATH`` after ``source scripts/env.sh``).

The ``.cfg`` reads the parser's ranges and defaults (``attention_bt.model.config``), so
the digest that ``--if-changed`` compares covers that package as well: a second run with
nothing changed writes nothing.

Run: ``python -m ros_adapter.codegen.cfggen [--out DIR] [--if-changed]``.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from .cli import generator_main

REPO = Path(__file__).resolve().parents[2]
CFG = REPO / "config" / "Attention.cfg"
DEFAULT_OUT = REPO / ".venv" / "ros"
TEMPLATES_ROOT = Path("/usr/share/dynamic_reconfigure")
PACKAGE = "attention_cfg"
MODULE = f"{PACKAGE}.cfg.AttentionConfig"
DIGEST = "cfg-digest"


def inputs() -> list[Path]:
    """Every file the generated module depends on: the ``.cfg``, this generator, the
    configuration model the ``.cfg`` reads, and dynamic_reconfigure's Python template."""
    model = sorted((REPO / "attention_bt" / "model").glob("*.py"))
    template = TEMPLATES_ROOT / "templates" / "ConfigType.py.template"
    return [CFG, Path(__file__).resolve(), *model, template]


def source_digest() -> str:
    digest = hashlib.sha256()
    for path in inputs():
        digest.update(str(path).encode())
        digest.update(path.read_bytes() if path.is_file() else b"(missing)")
    return digest.hexdigest()


def generate(out: Path = DEFAULT_OUT, cfg: Path = CFG) -> Path:
    """Run ``cfg`` into ``out/python/attention_cfg``; return the generated module's path.

    Raises RuntimeError naming what is missing or what the ``.cfg`` said.
    """
    template = TEMPLATES_ROOT / "templates" / "ConfigType.py.template"
    if not template.is_file():
        raise RuntimeError(
            f"{template} is missing: install Debian's libdynamic-reconfigure-config-init-mutex-dev"
        )
    package = out / "python" / PACKAGE
    with tempfile.TemporaryDirectory(prefix="attention-cfggen-") as tmp:
        work = Path(tmp)
        py_dir = work / "python"
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(
            [str(REPO), *(p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p)]
        )
        args = [str(TEMPLATES_ROOT), str(work / "bin"), str(work / "cpp"), str(py_dir)]
        proc = subprocess.run(
            [sys.executable, str(cfg), *args],
            cwd=work,  # the generator also writes a docs/ folder into the current one
            env=env,
            capture_output=True,
            text=True,
            check=False,
        )
        generated = py_dir / "cfg" / "AttentionConfig.py"
        if proc.returncode != 0 or not generated.is_file():
            raise RuntimeError(f"{cfg} failed ({proc.returncode}): {proc.stdout}{proc.stderr}")
        (py_dir / "__init__.py").write_text("", encoding="utf-8")
        if package.exists():
            shutil.rmtree(package)
        package.parent.mkdir(parents=True, exist_ok=True)
        shutil.copytree(py_dir, package)
    return package / "cfg" / "AttentionConfig.py"


def main(argv: list[str] | None = None) -> int:
    def module(out: Path) -> Path:
        return out / "python" / PACKAGE / "cfg" / "AttentionConfig.py"

    return generator_main(
        argv,
        description=__doc__.splitlines()[0],
        default_out=DEFAULT_OUT,
        digest_name=DIGEST,
        source_digest=source_digest,
        generate=lambda out: [f"{MODULE} generated into {generate(out)}"],
        generated=lambda out: module(out).is_file(),
        label="dynamic_reconfigure",
    )


if __name__ == "__main__":
    sys.exit(main())
