"""farsa: a config-driven experiment compiler for evolutionary robotics.

    cfg = farsa.compose(["+robot=icub", "+task=reach"])
    experiment = farsa.compile(cfg)
    experiment.num_parameters      # 46
    experiment.evolve()
"""

from __future__ import annotations

import importlib.util
import os
import sys
import warnings

# conf/, components/, robots/ and studies/ sit beside farsa/ in a checkout; the install (pip install -e .
# for a checkout) maps them to farsa.conf, farsa.components, farsa.robots and farsa.studies
if importlib.util.find_spec("farsa.conf") is None:
    raise ImportError("farsa is not installed: its conf/, components/, robots/ and studies/ are found only "
                      'through the install; run pip install -e ".[test]" in the checkout')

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
