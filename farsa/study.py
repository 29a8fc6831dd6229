"""A study's claims against the runs that measure them.

    python -m farsa.study NAME RUN_OR_SWEEP_OR_BENCH... [--out FILE]   # the table (and JSON)
    python -m farsa.study NAME --sweep SWEEP [OVERRIDES...]             # run one of its sweeps
    python -m farsa.study NAME --list                                    # its claims and sweeps

A study (`studies/NAME/study.yaml`) lists claims, each a reference figure (the paper's, or
what farsa recorded) and where its measured figure comes from: the latest post-evaluation of
the runs whose config matches, or a row of a `python -m farsa.bench --out` file. A run below
the claim's generation budget that falls short is reported as short *so far*.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import importlib.resources
import json
import pathlib
import subprocess
import sys

import yaml
from omegaconf import OmegaConf

from .errors import FarsaError, closest
from .runread import RunRecord


def studies() -> list[str]:
    root = importlib.resources.files("farsa.studies")
    return sorted(p.name for p in root.iterdir() if (p / "study.yaml").is_file())


def load(name: str) -> dict:
    path = importlib.resources.files("farsa.studies") / name / "study.yaml"
    if not path.is_file():
        raise FarsaError(f"no study '{name}'{closest(name, studies())}; the studies: {', '.join(studies())}")
    return yaml.safe_load(path.read_text())


def analyses() -> dict:
    """Each study's analysis commands (`analyses: {command: module}` in its study.yaml), by command."""
    found = {}
    for name in studies():
        for command, module in (load(name).get("analyses") or {}).items():
            found[command] = importlib.import_module(f"farsa.studies.{name}.{module}")
    return found


@dataclasses.dataclass
class Run:
    dir: pathlib.Path
    config: dict  # flattened: "task.name" -> value
    post: dict | None  # its latest post-evaluation
    generations: int  # generations run so far

    @property
    def label(self) -> str:
        at = f"gen {self.post['generation'] + 1}" if self.post else "no post-evaluation"
        return f"{self.dir.name}: seed {self.config.get('seed')}, {at}"


def _flat(tree: dict, prefix: str = "") -> dict:
    found = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            found |= _flat(value, f"{prefix}{key}.")
        else:
            found[f"{prefix}{key}"] = value
    return found


WITHDRAWN = "withdrawn.md"  # in a run dir: why its figures no longer count (its first line), kept as a record


def read_inputs(paths: list[str]) -> tuple[list[Run], list[dict], dict[str, str]]:
    """The runs under the given dirs (a run, a sweep, any folder of runs), the bench rows of .json
    files, and the withdrawn runs found (dir name -> why), which judge no claim."""
    runs, bench, withdrawn = [], [], {}
    for given in paths:
        path = pathlib.Path(given)
        if path.suffix == ".json" and path.is_file():
            rows = json.loads(path.read_text())
            if not isinstance(rows, list) or not all(isinstance(r, dict) and "case" in r for r in rows):
                raise FarsaError(f"{path}: not a `python -m farsa.bench --out` file (a list of rows with a 'case')")
            bench += rows
            continue
        if not path.is_dir():
            raise FarsaError(f"{path}: no such run dir, sweep dir or bench .json file")
        dirs = sorted({p.parent for p in path.rglob("run.mcap")})
        if not dirs:
            raise FarsaError(f"{path}: no run log (run.mcap) in it or below it")
        for run_dir in dirs:
            if (run_dir / WITHDRAWN).is_file():
                withdrawn[run_dir.name] = ((run_dir / WITHDRAWN).read_text().strip().splitlines() or ["withdrawn"])[0]
                continue
            record = RunRecord(run_dir)
            stats = record.generation_stats
            runs.append(Run(run_dir, _flat(OmegaConf.to_container(record.config, resolve=False)), record.post_evaluation,
                            stats[-1]["generation"] + 1 if stats else 0))
    return runs, bench, withdrawn


def _measure(spec: dict, runs: list[Run], bench: list[dict]) -> tuple[float | None, list[str], Run | None]:
    """(the figure, where it comes from, the runs behind it) for a claim's `measured` or `against`."""
    figure = spec["figure"]
    if "bench" in spec:
        rows = [r for r in bench if r["case"] == spec["bench"] and r.get("threads") == spec.get("threads", 1)]
        if not rows:
            return None, [], None
        return max(float(r[figure]) for r in rows), [f"bench {spec['bench']}, {spec.get('threads', 1)} thread"], None
    matching = [r for r in runs if r.post and figure in r.post
                and all(r.config.get(key) == value for key, value in spec["match"].items())]
    if not matching:
        return None, [], None
    scale = float(spec.get("scale", 1.0))
    pick = max if spec.get("take", "highest") == "highest" else min
    chosen = pick(matching, key=lambda r: r.post[figure])
    return float(chosen.post[figure]) * scale, [r.label for r in matching], chosen


def judge(claim: dict, runs: list[Run], bench: list[dict]) -> dict:
    value, sources, chosen = _measure(claim["measured"], runs, bench)
    other = _measure(claim["against"], runs, bench) if "against" in claim else None
    kind = claim["kind"]
    row = {"id": claim["id"], "source": claim["source"], "reference": claim["reference_text"], "unit": claim["unit"],
           "measured": value, "runs": sources}
    if other is not None:
        row |= {"against": other[0], "against_runs": other[1]}
    if value is None or (other is not None and other[0] is None):
        return row | {"verdict": "not measured"}
    if kind == "at_least":
        passed = value >= claim["reference"]
    elif kind == "at_most":
        passed = value <= claim["reference"]
    elif kind == "above":
        passed = value > other[0]
    elif kind == "within":
        passed = abs(value - other[0]) <= claim["tolerance"]
    else:
        raise FarsaError(f"study claim {claim['id']}: kind '{kind}' is none of at_least, at_most, above, within")
    if chosen:
        row["chosen"] = chosen.label
    if chosen and claim.get("also"):
        row["also"] = {name: chosen.post.get(name) for name in claim["also"]}
    if passed:
        return row | {"verdict": "pass"}
    budget = claim.get("budget", {}).get("generations")
    if chosen and budget and chosen.generations < budget:
        return row | {"verdict": f"short so far (gen {chosen.generations} of {budget})"}
    return row | {"verdict": "falls short"}


def _figure(value) -> str:
    return "-" if value is None else f"{value:,.4g}" if abs(value) < 1000 else f"{value:,.0f}"


def table(study: dict, rows: list[dict]) -> str:
    lines = [study["title"], ""]
    wide = max(len(study["reference"]), *(len(row["reference"]) for row in rows))
    header = f"{'claim':34} {study['reference']:>{wide}} {'measured':>14}  verdict"
    lines += [header, "-" * len(header)]
    for row in rows:
        measured = _figure(row["measured"]) + (f" vs {_figure(row['against'])}" if "against" in row else "")
        lines.append(f"{row['id']:34} {row['reference']:>{wide}} {measured:>14}  {row['verdict']}")
        extra = ", ".join(f"{k} {_figure(v * 100 if v is not None and k.endswith('_rate') else v)}"
                          for k, v in row.get("also", {}).items())
        chosen = f"; taken from {row['chosen']}" + (f" ({extra})" if extra else "") if "chosen" in row else ""
        lines.append(f"    {row['unit']}{chosen}; runs: {'; '.join(row['runs']) or 'none'}")
    return "\n".join(lines)


def sweep_command(study: dict, name: str, extra: list[str]) -> list[str]:
    """The `python -m farsa -m` command of one of the study's sweeps, with extra overrides replacing its values."""
    sweeps = study.get("sweeps", {})
    if name not in sweeps:
        raise FarsaError(f"no sweep '{name}'{closest(name, list(sweeps))}; this study's sweeps: {', '.join(sweeps) or 'none'}")
    sweep = sweeps[name]
    given = {o.split("=", 1)[0].lstrip("+") for o in extra if "=" in o}
    swept = [f"{key}={','.join(str(v).lower() if isinstance(v, bool) else str(v) for v in values)}"
             for key, values in sweep["sweep"].items() if key not in given]
    fixed = [o for o in sweep["overrides"] if o.split("=", 1)[0].lstrip("+") not in given or "=" not in o]
    return [sys.executable, "-m", "farsa", "-m", *fixed, *swept, *extra]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m farsa.study", description=__doc__.split("\n\n")[0])
    parser.add_argument("name", help=f"the study ({', '.join(studies())})")
    parser.add_argument("paths", nargs="*", help="run dirs, sweep dirs and bench --out files; with --sweep, overrides")
    parser.add_argument("--out", help="write the table's rows as JSON here")
    parser.add_argument("--sweep", help="run this sweep of the study (python -m farsa -m ...)")
    parser.add_argument("--list", action="store_true", help="list the study's claims and sweeps")
    args = parser.parse_intermixed_args(argv)
    try:
        study = load(args.name)
        if args.list:
            for claim in study["claims"]:
                print(f"{claim['id']:34} {claim['reference_text']:>34}  {claim['source']}")
            for name, sweep in study.get("sweeps", {}).items():
                print(f"sweep {name}: {sweep['what']}\n    {' '.join(sweep_command(study, name, [])[2:])}")
            return 0
        if args.sweep:
            command = sweep_command(study, args.sweep, args.paths)
            print(" ".join(command[1:]), flush=True)
            return subprocess.call(command)
        if not args.paths:
            raise FarsaError("give the runs to judge: run dirs, sweep dirs or bench .json files (or --list, --sweep)")
        runs, bench, withdrawn = read_inputs(args.paths)
        rows = [judge(claim, runs, bench) for claim in study["claims"]]
    except FarsaError as err:
        print(f"farsa.study: error: {err}", file=sys.stderr)
        return 2
    print(table(study, rows))
    for name, why in withdrawn.items():
        print(f"withdrawn, judging nothing: {name}: {why}")
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps({"study": args.name, "title": study["title"], "claims": rows,
                                                      "withdrawn": withdrawn}, indent=1))
        print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
