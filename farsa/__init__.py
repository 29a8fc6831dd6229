"""farsa: a config-driven experiment compiler for evolutionary robotics.

    cfg = farsa.compose(["+robot=icub", "+task=reach"])
    experiment = farsa.compile(cfg)
    experiment.num_parameters      # 46
    experiment.evolve()
"""

from __future__ import annotations

import os
import pathlib
import sys
import warnings

# conf/, components/ and robots/ sit beside farsa/ in a checkout; an install maps them to
# farsa.conf, farsa.components and farsa.robots. In a plain checkout, find them here.
_checkout = pathlib.Path(__file__).resolve().parent.parent
for _folder in ("conf", "components", "robots"):
    if (_checkout / _folder / "__init__.py").is_file() and not (pathlib.Path(__file__).parent / _folder).exists():
        if str(_checkout) not in __path__:
            __path__.append(str(_checkout))
        break

# dm_control probes for a display at import; headless machines need no warning about it
warnings.filterwarnings("ignore", message=".*DISPLAY environment variable.*")

# with no display, MuJoCo's offscreen renderer needs EGL (or OSMesa): the choice is made when
# mujoco is first imported, so it is made here, unless the user has made it
if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"


def compose(overrides: list[str] | None = None):
    """The checked config for command-line style overrides."""
    from .config import compose as _compose

    return _compose(overrides)


def compile(cfg):  # noqa: A001 - the verb is the point
    """The compiled Experiment for a composed config."""
    from .experiment import Experiment

    return Experiment(cfg)
