"""The documentation site: it builds with `mkdocs build --strict`, and every tutorial runs as printed.

A tutorial (docs/tutorials/*.md) runs top to bottom in a copy of the checkout:
- a ```python or ```yaml block whose first line is a comment naming a file (`# robots/thymio.py`)
  writes that file;
- a ```console block runs each `$ ` line in bash (a trailing `\\` continues it) and expects exit 0;
  where the block shows `farsa: error: ...` after the command, exit 2 and that line on stderr;
- any other ```python block runs as a script.
`<!-- test: stops after N s -->` before a console block: its one command runs until stopped (the
workbench); it must still be running after N s, having printed what the block shows.
`<!-- test: slow -->` anywhere on a page runs it with the slow checks only.
"""

import dataclasses
import os
import pathlib
import re
import shutil
import subprocess
import sys
import time

import pytest
from conftest import ONE_RAY, ROOT, copy_checkout

DOCS = ROOT / "docs"
BLOCK = re.compile(r"(?:<!-- test: stops after (\d+) s -->\s*\n)?```(\w+)[^\n]*\n(.*?)```", re.S)
FILE_LINE = re.compile(r"# ((?:components|conf|robots|studies)/\S+\.(?:py|yaml))\n")


@dataclasses.dataclass
class Step:
    kind: str  # "file", "console" or "script"
    text: str
    path: str = ""
    stop_after: int = 0


def steps(page: pathlib.Path) -> list[Step]:
    found = []
    for stop_after, language, body in BLOCK.findall(page.read_text()):
        named = FILE_LINE.match(body)
        if language in ("python", "yaml") and named:
            found.append(Step("file", body[named.end():], path=named.group(1)))
        elif language == "console":
            found.append(Step("console", body, stop_after=int(stop_after or 0)))
        elif language == "python":
            found.append(Step("script", body))
    return found


def commands(block: str) -> list[tuple[str, list[str]]]:
    """Each `$ ` command of a console block (continuations joined) and the output lines shown after it."""
    found: list[tuple[str, list[str]]] = []
    lines = iter(block.splitlines())
    for line in lines:
        if line.startswith("$ "):
            command = line[2:]
            while command.endswith("\\"):
                command = command[:-1] + " " + next(lines).strip()
            found.append((command, []))
        elif found and line.strip():
            found[-1][1].append(line.strip())
    return found


TUTORIALS = sorted((DOCS / "tutorials").glob("*.md"))


def _param(page: pathlib.Path):
    text = page.read_text()
    marks = [pytest.mark.slow] if "<!-- test: slow -->" in text else []
    if "$ ray start" in text:
        marks.append(ONE_RAY)
    return pytest.param(page, id=page.stem, marks=marks)


def test_every_tutorial_has_something_to_run():
    for page in TUTORIALS:
        assert any(step.kind == "console" for step in steps(page)), f"{page.name} runs no command"


def _checkout(where: pathlib.Path) -> pathlib.Path:
    copy_checkout(where)
    shutil.copytree(ROOT / "outputs" / "long-runs", where / "outputs" / "long-runs",
                    ignore=shutil.ignore_patterns("replays", "analysis", "workbench"))
    return where


def _environment(home: pathlib.Path) -> dict:
    home.mkdir()  # a home of its own: Ray's token, matplotlib's cache
    return {**os.environ, "HOME": str(home), "PATH": f"{pathlib.Path(sys.executable).parent}:{os.environ['PATH']}"}


def _run_console(step: Step, cwd: pathlib.Path, env: dict, page: str) -> None:
    for command, shown in commands(step.text):
        where = f"{page}: $ {command}"
        if step.stop_after:
            process = subprocess.Popen(["bash", "-c", f"exec {command}"], cwd=cwd, env=env, text=True,
                                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
            time.sleep(step.stop_after)
            alive = process.poll() is None
            process.terminate()
            output = process.communicate(timeout=60)[0]
            assert alive, f"{where} ended early:\n{output[-3000:]}"
            for line in shown:
                assert line.split("...")[0] in output, f"{where} did not print {line!r}:\n{output[-3000:]}"
            continue
        result = subprocess.run(["bash", "-c", command], cwd=cwd, env=env, text=True, capture_output=True, timeout=900)
        errors = [line for line in shown if line.startswith("farsa: error:")]
        if errors:
            assert result.returncode == 2, f"{where}: exit {result.returncode}, not 2\n{result.stderr[-3000:]}"
            assert errors[0].split("...")[0] in result.stderr, f"{where}: stderr {result.stderr[-2000:]}"
        else:
            assert result.returncode == 0, f"{where}: exit {result.returncode}\n{result.stdout[-2000:]}\n{result.stderr[-3000:]}"


@pytest.mark.parametrize("page", [_param(page) for page in TUTORIALS])
def test_the_tutorial_runs_as_printed(page, tmp_path):
    cwd = _checkout(tmp_path / "checkout")
    env = _environment(tmp_path / "home")
    try:
        _run_page(page, cwd, env)
    finally:
        if "$ ray start" in page.read_text():  # a failed page leaves no cluster behind
            subprocess.run(["ray", "stop", "--force"], cwd=cwd, env=env, capture_output=True, timeout=120)


def _run_page(page: pathlib.Path, cwd: pathlib.Path, env: dict) -> None:
    for step in steps(page):
        if step.kind == "file":
            target = cwd / step.path
            assert not target.exists(), f"{page.name}: {step.path} would replace a shipped file"
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(step.text)
        elif step.kind == "console":
            _run_console(step, cwd, env, page.name)
        else:
            result = subprocess.run([sys.executable, "-c", step.text], cwd=cwd, env=env, text=True,
                                    capture_output=True, timeout=900)
            assert result.returncode == 0, f"{page.name}: a script failed\n{step.text}\n{result.stderr[-3000:]}"


def test_the_site_builds_strict(tmp_path):
    result = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
                            cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-4000:]
    assert (tmp_path / "site" / "tutorials" / "reach" / "index.html").is_file()
    api = (tmp_path / "site" / "reference" / "interfaces" / "index.html").read_text()
    assert "run_trials" in api and "Kernel" in api  # the API pages are drawn from the docstrings
