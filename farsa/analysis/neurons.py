"""`neurons RUN [--generation G] [--trial K]`: FARSA's neuron monitor, as a picture.

Sensor, hidden and motor activations over one trial of the best individual, from the
run's replay log of that generation and trial if there is one, else simulated again.
"""

from __future__ import annotations

import pathlib

from ..runs.rerun import trajectory
from . import open_run
from .plots import figure, output_path, save


def add_arguments(parser) -> None:
    parser.add_argument("run", help="a run dir")
    parser.add_argument("--generation", type=int, default=None, help="whose best individual (default: the last)")
    parser.add_argument("--trial", type=int, default=0, help="which of that generation's trials (default 0)")


def run(args) -> list:
    record = open_run(args.run)
    path = trajectory(record, args.generation, args.trial)
    layers = [("sensors", path.sensors[1:], path.sensor_labels), ("hidden", path.hidden[1:], path.hidden_labels),
              ("motors", path.motors[1:], path.motor_labels)]
    layers = [layer for layer in layers if layer[1].size]
    fig, axes = figure(len(layers), 1, size=(9.0, 2.6 * len(layers)))
    time = path.time[1:]
    for ax, (name, values, labels) in zip(axes[:, 0], layers):
        for i, label in enumerate(labels):
            ax.plot(time, values[:, i], linewidth=1, label=label.split(":")[-1] if len(labels) <= 12 else None)
        ax.set_ylabel(f"{name}\n({len(labels)})")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        if len(labels) <= 12:
            ax.legend(fontsize=6, loc="center left", bbox_to_anchor=(1.0, 0.5))
    axes[-1, 0].set_xlabel("time (s)")
    generation = path.info.get("generation")
    axes[0, 0].set_title(f"best of generation {generation}, trial {args.trial}: fitness {path.fitness:.4g}")
    name = f"neurons_gen{generation:05d}_trial{args.trial:03d}.png"
    return [save(fig, output_path(args.out, pathlib.Path(args.run), name))]
