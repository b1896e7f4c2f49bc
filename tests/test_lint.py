"""The tree is lint-clean (ruff, configured in ruff.toml and pinned in
requirements-test.txt) and parses as Python 3.9, the oldest Python a
supported QGIS ships (3.22 on Windows and macOS)."""

import ast
import os
import shutil
import subprocess
import sys

import pytest
from conftest import ROOT

SKIPPED = {".git", ".venv", ".venv-bench", ".venv-orthority", ".build", "dist", "ext-libs",
           "__pycache__", ".hypothesis", "demo_output"}


def python_files():
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = sorted(d for d in dirs if d not in SKIPPED)
        yield from (os.path.join(folder, f) for f in sorted(files) if f.endswith(".py"))


def test_ruff_finds_nothing():
    ruff = os.path.join(os.path.dirname(sys.executable), "ruff")
    ruff = ruff if os.path.exists(ruff) else shutil.which("ruff")
    if ruff is None:
        pytest.skip("ruff is not installed (make setup installs it)")
    out = subprocess.run([ruff, "check", "--no-cache", "."], cwd=ROOT, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def test_every_file_parses_as_python_3_9():
    for path in python_files():
        with open(path, encoding="utf-8") as fh:
            ast.parse(fh.read(), path, feature_version=(3, 9))
