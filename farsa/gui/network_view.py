"""The controller drawn as layers of labelled neurons (SVG), from the connections the network
declares (`Network.connections`): blue for positive and red for negative weights, as wide as
their magnitude, grey where a connection has no weight (an RBF unit's input), arcs within a
layer for recurrent ones; each neuron filled by its output; lesioned neurons crossed out, driven
ones ringed. Hovering a connection shows its weight; a neuron, its output and parameters."""

from __future__ import annotations

import html

import numpy as np


def neuron_names(network) -> dict[str, str]:
    """label -> the one name the page shows for that neuron everywhere (view, monitor, mixer): the
    clamp label the command line takes, then what the sensor or motor declares it outputs."""
    declared = {"sensor": list(network.inputs), "motor": list(network.outputs)}
    names = {}
    for label in network.neuron_labels():
        layer, index = label.split(".")
        outputs = declared.get(layer, [])
        names[label] = f"{label} {outputs[int(index)].split(':')[-1]}" if int(index) < len(outputs) else label
    return names


def svg(network, sensors: np.ndarray, hidden: np.ndarray, motors: np.ndarray, clamp: dict[str, float],
        width: int = 380) -> str:
    layers = {"sensor": (list(network.inputs), sensors), "hidden": ([f"hidden.{j}" for j in range(len(hidden))], hidden),
              "motor": (list(network.outputs), motors)}
    names = neuron_names(network)
    tallest = max(len(labels) for labels, _ in layers.values())
    row, height = 22, 22 * max(tallest, 1) + 20
    # room for the whole names either side (about 5 px a character at this font size), never cut
    left = 20 + 5 * max((len(names.get(f"sensor.{k}", "")) for k in range(len(layers["sensor"][0]))), default=0)
    right = 20 + 5 * max((len(names.get(f"motor.{k}", "")) for k in range(len(layers["motor"][0]))), default=0)
    width = max(width, left + right + 120)
    columns = {"sensor": left, "hidden": (left + width - right) // 2, "motor": width - right}
    where = {}
    for layer, (labels, _) in layers.items():
        top = (height - row * len(labels)) / 2 + row / 2
        for k in range(len(labels)):
            where[layer, k] = (columns[layer], top + k * row)
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="9">']
    weights = network.connections(0)
    biggest = max((abs(w) for *_, w in weights if w is not None), default=1.0) or 1.0
    for a, b, w in weights:
        (x1, y1), (x2, y2) = where[_place(a)], where[_place(b)]
        colour = "#999" if w is None else "#2b6cd4" if w >= 0 else "#d43b2b"
        width = 0.6 if w is None else 0.3 + 2.7 * abs(w) / biggest
        hint = f"{names.get(a, a)} -> {names.get(b, b)}" + ("" if w is None else f": weight {w:.4g}")
        if x1 == x2:  # within a layer (recurrent): an arc beside the column
            bend = x1 + 25 + 0.5 * abs(y2 - y1) + (12 if y1 == y2 else 0)
            shape = f'<path d="M {x1} {y1} C {bend} {y1 - 10} {bend} {y2 + 10} {x2} {y2}" fill="none" '
        else:
            shape = f'<line x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}" '
        parts.append(f'{shape}stroke="{colour}" stroke-width="{width:.2f}" opacity="0.55"><title>{html.escape(hint)}</title>'
                     + ("</path>" if x1 == x2 else "</line>"))
    own = network.neuron_parameters(0)
    for layer, (labels, values) in layers.items():
        for k, label in enumerate(labels):
            x, y = where[layer, k]
            value = float(np.clip(values[k], 0.0, 1.0)) if k < len(values) else 0.0
            shade = int(255 - 200 * value)
            name = label if layer == "hidden" else f"{layer}.{k}"
            ring = "#1a9c3a" if name in clamp and clamp[name] != 0.0 else "#222"
            parts.append(f'<circle cx="{x}" cy="{y}" r="7" fill="rgb(255,{shade},{int(shade * 0.4)})" stroke="{ring}" '
                         f'stroke-width="{2.5 if name in clamp else 1}"><title>{html.escape(_hover(names.get(name, name), value, own.get(name, {})))}'
                         f'</title></circle>')
            if name in clamp and clamp[name] == 0.0:  # lesioned
                parts.append(f'<line x1="{x - 8}" y1="{y - 8}" x2="{x + 8}" y2="{y + 8}" stroke="#000" stroke-width="2"/>')
            text = html.escape(names.get(name, name))
            anchor, dx = ("end", -10) if layer == "sensor" else ("start", 10)
            parts.append(f'<text x="{x + dx}" y="{y + 3}" text-anchor="{anchor}">{text}</text>')
    parts.append("</svg>")
    return "".join(parts)


def _place(label: str) -> tuple[str, int]:
    layer, index = label.split(".")
    return layer, int(index)


def _hover(name: str, value: float, parameters: dict[str, float]) -> str:
    return "\n".join([f"{name}: output {value:.3f}", *(f"{key} {v:.4g}" for key, v in parameters.items())])
