"""Components by kind and name: the built-ins plus third-party entry points.

A third-party package adds components with an entry point in the group
`farsa.components` that names a module; importing it runs its `@register` calls.
"""

from __future__ import annotations

import importlib
import pkgutil
from importlib import metadata

from .errors import FarsaError, UnknownComponentError, closest

KINDS = ("robot", "sensor", "actuator", "network", "neuron", "algorithm", "task", "engine", "evaluator", "logger")
ENTRY_POINT_GROUP = "farsa.components"
BUILTIN_PACKAGES = ("farsa.components", "farsa.robots")

_components: dict[str, dict[str, type]] = {kind: {} for kind in KINDS}
_loaded = False


def register(kind: str, name: str):
    """Class decorator: make a component findable as (kind, name)."""
    if kind not in KINDS:
        raise ValueError(f"unknown component kind '{kind}'; kinds: {', '.join(KINDS)}")

    def decorate(cls):
        from .interfaces import BASES

        if not issubclass(cls, BASES[kind]):
            raise TypeError(f"{kind} '{name}' ({cls.__module__}.{cls.__qualname__}) must derive from "
                            f"farsa.interfaces.{BASES[kind].__name__}")
        cls.kind, cls.name = kind, name
        _components[kind][name] = cls
        return cls

    return decorate


def load_builtins() -> None:
    """Import every built-in component module and every plugin, once."""
    global _loaded
    if _loaded:
        return
    _loaded = True
    for package_name in BUILTIN_PACKAGES:
        package = importlib.import_module(package_name)
        for info in pkgutil.walk_packages(package.__path__, package_name + "."):
            if not info.name.rsplit(".", 1)[-1].startswith("_"):
                importlib.import_module(info.name)
    for entry in metadata.entry_points(group=ENTRY_POINT_GROUP):
        try:
            entry.load()
        except Exception as err:  # a broken plugin must not read like a farsa bug
            raise FarsaError(
                f"plugin entry point '{entry.name} = {entry.value}' (group {ENTRY_POINT_GROUP}) "
                f"failed to load: {type(err).__name__}: {err}; fix or uninstall that package"
            ) from err


def available(kind: str) -> list[str]:
    load_builtins()
    return sorted(_components[kind])


def lookup(kind: str, name: str) -> type:
    load_builtins()
    try:
        return _components[kind][name]
    except KeyError:
        raise UnknownComponentError(
            f"unknown {kind} '{name}'{closest(name, _components[kind])}; "
            f"available: {', '.join(available(kind)) or 'none'}"
        ) from None


def listing() -> str:
    """Every registered component, kind by kind, with the start of its docstring."""
    lines = []
    for kind in KINDS:
        lines.append(f"{kind}:")
        for name in available(kind):
            cls = _components[kind][name]
            doc = (cls.__doc__ or importlib.import_module(cls.__module__).__doc__ or "").strip()
            paragraph = " ".join(doc.split("\n\n")[0].split())
            lines.append(f"  {name:<18} {paragraph[:100] + '...' if len(paragraph) > 100 else paragraph}")
    return "\n".join(lines)


def key_listing() -> str:
    """Every registered component with each key of its Config: type, default and declared range."""
    import dataclasses
    import typing

    def keys(config_cls, prefix=""):
        hints = typing.get_type_hints(config_cls)
        for field in dataclasses.fields(config_cls):
            hint = hints[field.name]
            if dataclasses.is_dataclass(hint):
                yield from keys(hint, f"{prefix}{field.name}.")
                continue
            default = field.default if field.default is not dataclasses.MISSING else (
                field.default_factory() if field.default_factory is not dataclasses.MISSING else "(required)")
            rule = field.metadata.get("range")
            shown = hint.__name__ if isinstance(hint, type) else str(hint).replace("typing.", "")
            yield f"      {prefix}{field.name}: {shown} = {default!r}" + (f"  ({rule.text()})" if rule else "")

    lines = []
    for kind in KINDS:
        lines.append(f"{kind}:")
        for name in available(kind):
            lines.append(f"  {name}")
            lines += [k for k in keys(_components[kind][name].Config) if not k.startswith("      name:")]
    return "\n".join(lines)


if __name__ == "__main__":  # components register into farsa.registry, not into this __main__ copy
    import sys

    from farsa import registry

    print(registry.key_listing() if "--keys" in sys.argv[1:] else registry.listing())
