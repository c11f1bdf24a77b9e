"""`pipeline/` is robot-agnostic: importing all of it must not pull in PyBullet (or demo/)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

SCRIPT = """
import importlib, pkgutil, sys
import pipeline
names = [m.name for m in pkgutil.iter_modules(pipeline.__path__, "pipeline.")]
for name in names:
    importlib.import_module(name)
assert len(names) >= 10, names
heavy = sorted(m for m in sys.modules if m.split(".")[0] in ("pybullet", "pybullet_data", "demo", "cv2"))
print(len(names), heavy)
sys.exit(1 if heavy else 0)
"""


def test_pipeline_imports_without_pybullet():
    result = subprocess.run([sys.executable, "-c", SCRIPT], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
