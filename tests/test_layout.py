"""The house rules of docs/architecture.md, checked: small modules and classes, few modules at
the top of demo/, no import cycle, pipeline/ free of demo/ and PyBullet at import time."""
from __future__ import annotations

import ast
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SOURCES = sorted(p for root in ("demo", "pipeline") for p in (REPO / root).rglob("*.py"))


def module_name(path: Path) -> str:
    parts = path.relative_to(REPO).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def test_no_module_over_400_lines_and_no_class_over_250():
    long_modules = {str(p.relative_to(REPO)): n for p in SOURCES if (n := len(p.read_text().splitlines())) > 400}
    assert not long_modules
    long_classes = []
    for path in SOURCES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef) and node.end_lineno - node.lineno + 1 > 250:
                long_classes.append(f"{path.relative_to(REPO)}:{node.name}")
    assert not long_classes


def test_at_most_eight_modules_directly_in_demo():
    assert len(list((REPO / "demo").glob("*.py"))) <= 8


def top_level_imports(path: Path) -> set[str]:
    """Modules of this project imported when ``path`` is imported (not inside functions)."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parent + ([base] if base else []))
            found.add(base)
            found |= {f"{base}.{a.name}" for a in node.names}
    known = {module_name(p) for p in SOURCES}
    return {m for m in found if m in known and m != name}


def test_no_import_cycle():
    graph = {module_name(p): top_level_imports(p) for p in SOURCES}
    state: dict[str, int] = {}

    def visit(node, trail):
        state[node] = 1
        for nxt in graph.get(node, ()):
            if state.get(nxt) == 1:
                raise AssertionError("import cycle: " + " -> ".join(trail[trail.index(nxt):] + [nxt]))
            if nxt not in state:
                visit(nxt, trail + [nxt])
        state[node] = 2

    for node in graph:
        if node not in state:
            visit(node, [node])


def test_pipeline_imports_neither_demo_nor_pybullet():
    for path in (REPO / "pipeline").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not [n for n in names if n.startswith(("demo", "pybullet"))], path


def test_simulating_an_episode_does_not_import_scikit_learn():
    """Data generation and sweep workers run episodes without a model file: importing
    scikit-learn there costs each worker 1-1.5 s of its start (measured in `phri-demo dataset`)."""
    import subprocess
    import sys

    code = ("import sys, demo.env, demo.case, demo.dataset.generation, demo.sensors.faults, pipeline.runtime; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('sklearn', 'scipy')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).resolve().parents[1]).stdout.strip()
    assert out == "[]", out
