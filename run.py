#!/usr/bin/env python3
"""Set-up and entry points on a fresh machine with only Python >= 3.11 and pip.

    python3 run.py study [snakemake args...]   run the reference study (configs/paper.yaml)
    python3 run.py test  [pytest args...]      run the test suite
    python3 run.py lint  [ruff args...]        lint the tree (ruff check)

Each creates `.venv` and installs the project into it (editable, with the test extras) at
the versions of `constraints.txt`, the lock file the project is tested with, when it is
missing or when pyproject.toml or constraints.txt changed since the last install.
"""

import hashlib
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
STAMP = VENV / ".installed-sha256"
LOCK = ROOT / "constraints.txt"


def ensure_env() -> None:
    want = hashlib.sha256((ROOT / "pyproject.toml").read_bytes() + LOCK.read_bytes()).hexdigest()
    if STAMP.exists() and STAMP.read_text().strip() == want and (BIN / "python").exists():
        return
    if not (BIN / "python").exists():
        print(f"run.py: creating {VENV}", flush=True)
        venv.create(VENV, with_pip=True)
    print("run.py: installing the project and its dependencies into .venv", flush=True)
    pip = [str(BIN / "python"), "-m", "pip", "install", "--quiet", "--disable-pip-version-check"]
    subprocess.run(pip + ["--upgrade", "pip"], check=True)
    subprocess.run(pip + ["-c", str(LOCK), "-e", f"{ROOT}[test]"], check=True)
    STAMP.write_text(want + "\n")


def main() -> int:
    # the tests on both cores; the users of a session fixture (a study run) share a worker
    verbs = {"study": ["snakemake"], "test": ["pytest", "-n", "2", "--dist", "loadgroup"],
             "lint": ["ruff", "check"]}
    if len(sys.argv) < 2 or sys.argv[1] not in verbs:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    ensure_env()
    tool, *fixed = verbs[sys.argv[1]]
    cmd = [str(BIN / tool), *fixed, *sys.argv[2:]]
    env = dict(os.environ, PATH=f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}")
    env.pop("PYTHONPATH", None)
    return subprocess.run(cmd, cwd=ROOT, env=env).returncode


if __name__ == "__main__":
    sys.exit(main())
