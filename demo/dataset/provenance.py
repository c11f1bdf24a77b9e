"""What a data set or a run was made with: the code's fingerprint and the software versions."""
from __future__ import annotations

import platform
from pathlib import Path


def code_fingerprint() -> str:
    """A hash of the project's code (demo/, pipeline/, urdf/): what a kept episode was made with."""
    import hashlib

    import demo
    import pipeline

    digest = hashlib.sha256()
    roots = [Path(demo.__file__).parent, Path(pipeline.__file__).parent, Path(demo.__file__).parents[1] / "urdf"]
    for root in roots:
        for path in sorted(p for p in root.rglob("*") if p.suffix in (".py", ".urdf") and p.is_file()):
            digest.update(str(path.relative_to(root.parent)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


def software_versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    versions = {"python": platform.python_version()}
    for package in ("numpy", "pybullet", "scikit-learn", "joblib"):
        try:
            versions[package] = version(package)
        except PackageNotFoundError:
            versions[package] = "unknown"
    return versions
