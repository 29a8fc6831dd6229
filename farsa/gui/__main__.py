"""`python -m farsa.gui RUN|SWEEP [--job K] [--port P] [--host H] [--no-browser]`: the workbench in the browser.

A SWEEP (a multirun dir) shows its conditions' curves and explores one of its jobs (--job).

It listens on 127.0.0.1 (from another machine: `ssh -L 8080:127.0.0.1:8080 HOST`, then open
http://127.0.0.1:8080). Another address only with --host, and a warning: whoever reaches the
port can drive the app. Nothing the page sends is run as code or used as a path.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time
import webbrowser

from ..errors import FarsaError
from ..view import port_free



def _run_of(path: pathlib.Path, job: int) -> tuple[pathlib.Path, pathlib.Path | None]:
    """(the run dir to explore, the sweep dir or None) for a run or a sweep dir."""
    from ..runread import log_parts

    if log_parts(path) or not path.is_dir():
        return path, None
    from ..analysis import open_sweep

    runs = list(open_sweep(path).runs.values())
    if not 0 <= job < len(runs):
        raise FarsaError(f"--job {job}: the sweep at {path} has jobs 0..{len(runs) - 1}")
    return runs[job].dir, path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m farsa.gui", description=__doc__.splitlines()[0])
    parser.add_argument("run", help="a run dir made by python -m farsa, or a sweep (multirun) dir")
    parser.add_argument("--job", type=int, default=0, help="for a sweep: the job to explore (default: the first)")
    parser.add_argument("--port", type=int, default=8080)
    parser.add_argument("--host", default="127.0.0.1", help="the address to listen on (default: this machine only)")
    parser.add_argument("--no-browser", action="store_true", help="do not open a browser")
    parser.add_argument("--seconds", type=float, default=None, help="stop after this long (tests)")
    args = parser.parse_args(argv)
    try:
        from .. import registry

        registry.load_builtins()
        if not port_free(args.host, args.port):
            raise FarsaError(f"port {args.port} is in use on {args.host}; pick another with --port")
        if args.host not in ("127.0.0.1", "localhost", "::1"):
            print(f"farsa.gui: warning: listening on {args.host}: anyone who reaches port {args.port} can drive this app",
                  file=sys.stderr)
        import viser

        from ..runread import RunRecord
        from .app import Workbench

        run_dir, sweep_dir = _run_of(pathlib.Path(args.run), args.job)
        RunRecord(run_dir)  # no run there, or no log: one line before any server starts
        server = viser.ViserServer(host=args.host, port=args.port, label="farsa workbench", verbose=False)
        try:
            Workbench(run_dir, server, sweep_dir)
        except BaseException:
            server.stop()
            raise
    except FarsaError as err:
        print(f"farsa.gui: error: {err}", file=sys.stderr)
        return 2
    url = f"http://{args.host}:{args.port}"
    print(f"farsa workbench: {url}", flush=True)
    if not args.no_browser:
        webbrowser.open(url)
    started = time.monotonic()
    try:
        while args.seconds is None or time.monotonic() - started < args.seconds:
            time.sleep(0.5)
    except KeyboardInterrupt:
        pass
    server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
