"""What the tracker mirrors share: their optional packages, the run's flat parameters, and a
tracker run id kept in the run dir, so a resumed run continues its tracker run."""

from __future__ import annotations

import importlib
import pathlib
import uuid

from farsa.errors import FarsaError


def tracker_module(name: str, package: str):
    """Import a tracker's package, or say which extra brings it."""
    try:
        return importlib.import_module(name)
    except ImportError:
        raise FarsaError(f"logger needs {package}: pip install -e \".[trackers]\"") from None


def flat(config: dict, prefix: str = "") -> dict[str, str | float | int | bool]:
    """{"algorithm.name": "steady_state", "seed": 1, ...}: the scalars of a nested config."""
    found = {}
    for key, value in config.items():
        if isinstance(value, dict):
            found |= flat(value, f"{prefix}{key}.")
        elif isinstance(value, (str, int, float, bool)) or value is None:
            found[f"{prefix}{key}"] = value if value is not None else "null"
    return found


def run_id(run_dir: pathlib.Path, tracker: str, resumed: bool, make=lambda: uuid.uuid4().hex[:16]) -> str:
    """The tracker run's id: kept in <run dir>/<tracker>_run_id, read back when the run resumes."""
    path = pathlib.Path(run_dir) / f"{tracker}_run_id"
    if resumed and path.is_file():
        return path.read_text().strip()
    made = make()
    path.write_text(made + "\n")
    return made
