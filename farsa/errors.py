"""Errors a user can act on: one line that names the culprit and the fix."""

from __future__ import annotations

import difflib


class FarsaError(Exception):
    """Bad input; the CLI prints the message on one line and exits 2."""


class ConfigKeyError(FarsaError):
    pass


class UnknownComponentError(FarsaError):
    pass


class MissingPartsError(FarsaError):
    pass


def closest(word: str, options) -> str:
    """' (did you mean X?)' for the closest of options, or ''."""
    match = difflib.get_close_matches(str(word), [str(o) for o in options], n=1, cutoff=0.5)
    return f" (did you mean '{match[0]}'?)" if match else ""


RULES: dict[str, str] = {}  # every key a component has checked, and its rule: the workbench shows them


def require(ok: bool, key: str, rule: str, value) -> None:
    """Raise a FarsaError naming the key, the rule and the value given, unless ok."""
    RULES[key] = rule
    if not ok:
        raise FarsaError(f"{key} must be {rule}, got {value!r}")
