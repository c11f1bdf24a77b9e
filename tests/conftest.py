"""Shared test fixtures."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def wong2023_dir() -> Path:
    """The paper's real data (read-only, never copied into the repository). Set PHRI_WONG2023 to
    the folder that holds its `datasets/`; by default the tests look for the project's shared
    reference folder beside the checkout (`../shared/reference/wong2023`), and skip without it."""
    root = Path(os.environ.get("PHRI_WONG2023", REPO.parent / "shared" / "reference" / "wong2023"))
    if not (root / "datasets").is_dir():
        pytest.skip(f"the paper's data is not at {root} (set PHRI_WONG2023 to its folder)")
    return root


@pytest.fixture
def world():
    """A fresh simulated cell (pads keep their colour: nothing to redraw), closed after the test."""
    from demo.cell.world import World, WorldConfig

    w = World(WorldConfig(recolour_pads=False))
    yield w
    w.close()


@pytest.fixture(scope="session")
def body_collision_compared(tmp_path_factory):
    """One paired run of the shortest scenario with video through `compare` (about 30 s), shared
    by the tests of its files and of its report page: (output folder, returned summary)."""
    from demo.runs.comparison import compare

    out = tmp_path_factory.mktemp("compared")
    return out, compare(out, ("body_collision",), jobs=2, video=True)
