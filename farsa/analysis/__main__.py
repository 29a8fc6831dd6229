"""`python -m farsa.analysis <command> ...`: pictures and tables from run logs.

The framework's commands are here; a study adds its own (`analyses:` in its study.yaml: the
paper's reach-accuracy and grasp-success are studies/massera2014's). Each command writes its PNG, MP4 or markdown to --out (default: inside the run or sweep
dir, under analysis/) and prints the path.
"""

from __future__ import annotations

import argparse
import sys

from ..errors import FarsaError
from ..study import analyses
from . import archive, coverage, fitness, lesion, neurons, video

COMMANDS = {
    "fitness": fitness,
    "neurons": neurons,
    "replay": video,
    "lesion": lesion,
    "archive": archive,
    "coverage": coverage,
    **analyses(),
}


def parser() -> argparse.ArgumentParser:
    main = argparse.ArgumentParser(prog="python -m farsa.analysis", description=__doc__.splitlines()[0])
    commands = main.add_subparsers(dest="command", required=True, metavar="command")
    for name, module in COMMANDS.items():
        sub = commands.add_parser(name, help=module.__doc__.splitlines()[0].split(": ", 1)[-1],
                                  description=module.__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
        module.add_arguments(sub)
        sub.add_argument("--out", default=None, help="where to write (default: <run or sweep dir>/analysis/...)")
    return main


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        written = COMMANDS[args.command].run(args)
    except FarsaError as err:
        print(f"farsa.analysis {args.command}: error: {err}", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
