"""The README's CellEnv loop runs as written, and with the model it loads the robot yields to
the guided touch (without one it never would)."""
from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def python_blocks(text: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_the_readme_cellenv_loop_runs_and_the_robot_decides():
    blocks = [b for b in python_blocks(README.read_text()) if "CellEnv(" in b]
    assert len(blocks) == 1
    code = blocks[0].replace("env.close()", "")  # keep the finished env to look at
    code = code.replace("observation, reward, terminated, truncated, info = env.step()",
                        "observation, reward, terminated, truncated, info = env.step(); records.append(info['record'])")
    scope = {"records": []}
    exec(compile(code, str(README), "exec"), scope)
    env, records = scope["env"], scope["records"]
    try:
        assert records and records[-1].t >= env.script.duration - 0.2
        assert any(r.stiffness == "compliant" for r in records)  # the robot's own decision, from the model
        assert any(r.stiffness == "stiff" and r.gamma == 1.0 for r in records)  # and the distraction stiffens it
    finally:
        env.close()
