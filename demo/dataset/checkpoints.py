"""Episodes kept as they end, so a stopped `phri-demo dataset` resumes where it was.

Beside ``NAME.csv`` the folder ``NAME.episodes/`` holds one file per finished episode (written
to a temporary name, then renamed: a file there is whole) and the recipe they belong to. A new
run with the same recipe loads them and simulates only the rest; once the dataset files are
written the folder goes. The files are pickles of this program's own records, read back only by
the same program: a cache, not a format to share.
"""
from __future__ import annotations

import json
import os
import pickle
import shutil
import sys
from pathlib import Path

from pipeline.errors import InputError


def checkpoint_dir(out_csv: Path) -> Path:
    return out_csv.with_name(out_csv.stem + ".episodes")


class EpisodeCheckpoints:
    def __init__(self, out_csv: Path, recipe: dict):
        self.folder = checkpoint_dir(Path(out_csv))
        self.recipe = recipe
        recipe_file = self.folder / "recipe.json"
        if self.folder.exists() and not self.folder.is_dir():
            raise InputError(f"{self.folder}: exists and is not a folder (it keeps finished episodes); "
                             "move it or choose another --out")
        if recipe_file.is_file():
            try:
                kept = json.loads(recipe_file.read_text())
            except (OSError, UnicodeDecodeError, ValueError) as exc:
                raise InputError(f"{recipe_file}: cannot read it ({exc}); delete {self.folder} to start "
                                 "the episodes over") from None
            if kept != recipe:
                raise InputError(f"{self.folder} holds episodes of another recipe or of another version of "
                                 "the code; delete it or choose another --out")
        else:
            self.folder.mkdir(parents=True, exist_ok=True)
            recipe_file.write_text(json.dumps(recipe, indent=2) + "\n")

    def _path(self, index: int) -> Path:
        return self.folder / f"episode_{index:05d}.pkl"

    def load(self, index: int):
        """The episode's recording if a run before this one finished it, else None."""
        path = self._path(index)
        if not path.is_file():
            return None
        try:
            with path.open("rb") as f:
                return pickle.load(f)
        except (pickle.UnpicklingError, EOFError, AttributeError, ImportError, ValueError, TypeError) as exc:
            # damaged, or written by another version of the code: said, and the episode runs again
            print(f"note: {path}: not a finished episode of this version ({type(exc).__name__}); running it again",
                  file=sys.stderr)
            path.unlink(missing_ok=True)
            return None

    def save(self, index: int, recording) -> None:
        path = self._path(index)
        tmp = path.with_suffix(".tmp")
        with tmp.open("wb") as f:
            pickle.dump(recording, f, protocol=pickle.HIGHEST_PROTOCOL)
            f.flush()
            os.fsync(f.fileno())  # on disk before the name says finished (a power cut keeps no half file)
        os.replace(tmp, path)

    def remove(self) -> None:
        shutil.rmtree(self.folder, ignore_errors=True)
