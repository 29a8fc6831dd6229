"""The workbench's page, built with viser (a 3D scene and GUI widgets served to the browser
over its own WebSocket): pick an individual and a trial, watch it live, lesion and drive
neurons, follow the run's curves, post-evaluate with the current lesions and clamps."""

from __future__ import annotations

import datetime
import pathlib
import threading
import time

import numpy as np

from ..runs import checkpoint
from ..errors import FarsaError
from ..evolution import tables
from ..runs.post_evaluate import write_test_log
from ..runs.rerun import cell_elites, generation_trials, rebuild
from ..runread import RunRecord, log_parts
from . import network_view
from .live import LiveTrial
from .scene import VIEWS, Scene

RESULT = "the run's result (as action=test selects it)"
MODES = ("free", "lesion", "drive")
# the timeline's keys: viser hotkey name -> the control it works
SHORTCUTS = {"space": "play or pause", "arrowright": "step", "arrowleft": "step back", "N": "next trial", "R": "restart"}


class Workbench:
    def __init__(self, run_dir, server, sweep_dir=None):
        self.run_dir, self.sweep_dir = pathlib.Path(run_dir), sweep_dir
        self.record = RunRecord(self.run_dir)
        if not self.record.best:
            raise FarsaError(f"{self.record.path} has no generation yet: nothing to watch")
        self.experiment = rebuild(self.record)
        self.server, self.network = server, self.experiment.network
        self.clamp: dict[str, float] = {}
        self.live: LiveTrial | None = None
        self.last_drawn, self.last_charted, self.loads, self.shown_step = 0.0, 0.0, 0, 0
        self.trial_note = ""
        self.events: list[str] = []
        model = self.experiment.model  # the robot's bodies carry its prefix ("icub/r_thumb_3"); props do not
        self.robot_bodies = {model.body(b).name.split("/")[-1] for b in range(model.nbody) if "/" in model.body(b).name}
        self.trace: list[np.ndarray] = []
        self.scene = Scene(server, self.experiment.model, qpos=self.experiment.qpos0, focus=self.experiment.task.focus_sites(),
                           spec=self.experiment.world.spec, looks=self.experiment.robot.visual_meshes())
        self._build_gui()
        self.load()
        threading.Thread(target=self._follow_the_run, daemon=True).start()

    # -- what can be watched --------------------------------------------------------------
    def individuals(self) -> dict[str, tuple]:
        """label -> (genome or None for the run's result, generation or None): the run's result, a
        quality-diversity run's elites by cell (fittest first), the final population's candidates (a
        GA's parents, from the checkpoint) and every generation's champion."""
        finals, elites = {}, {}
        if (self.run_dir / checkpoint.NAME).exists():
            state = checkpoint.load(self.run_dir)
            if state["algorithm"].get("best_params") is not None:
                last, algorithm = int(state["generation"]), self.experiment.make_algorithm()
                finals = {f"final candidate {i} (generation {last})": (genome, last)
                          for i, genome in enumerate(algorithm.candidates(state["algorithm"]))}
                elites = {f"elite of cell {list(cell)} (fitness {fitness:.4g})": (genome, last)
                          for cell, fitness, genome in cell_elites(algorithm, state["algorithm"])}
        found = {f"generation {b['generation']} champion (fitness {b['fitness']:.4g})": (np.array(b["genome"]), b["generation"])
                 for b in reversed(self.record.best)}
        return {RESULT: (None, None)} | elites | finals | found

    def _trials_of(self, generation, trial_set: str) -> tuple[dict, dict]:
        if trial_set == "post-evaluation trials" or generation is None:
            return self.experiment.task.post_evaluation_trials(), self.experiment.task.initial_curriculum()
        return generation_trials(self.record, self.experiment, generation)

    def chosen(self) -> tuple[np.ndarray, int | None]:
        genome, generation = self.individuals()[self.pick.value]
        if genome is None:  # the post-evaluated genome, as the run (or action=test) logged it
            logged = self.record.post_evaluation
            genome = np.array(logged["genome"]) if logged and "genome" in logged else self.record.best_genome()
        return genome, generation

    # -- the page --------------------------------------------------------------------------
    def _build_gui(self) -> None:
        gui = self.server.gui
        gui.configure_theme(control_width="large", show_share_button=False)
        with gui.add_folder("Individual and trial"):
            self.pick = gui.add_dropdown("individual", tuple(self.individuals()), initial_value=RESULT)
            self.trial_set = gui.add_dropdown("trials", ("its generation's training trials", "post-evaluation trials"),
                                              initial_value="post-evaluation trials")
            self.trial = gui.add_number("trial", initial_value=0, min=0, step=1)
            gui.add_button("load").on_click(lambda _: self.load())
            self.camera = gui.add_dropdown("camera", VIEWS, initial_value=VIEWS[0])
            self.camera.on_update(lambda _: self.scene.set_view(self.camera.value))
            if self.scene.collision_shapes:
                shapes = gui.add_checkbox("collision shapes", initial_value=False)
                shapes.on_update(lambda _: self.scene.show_collision_shapes(shapes.value))
        with gui.add_folder("Simulation"):
            buttons = gui.add_button_group("control", ("play", "pause", "step back", "step", "next trial", "restart"))
            buttons.on_click(lambda event: self._control(event.target.value))
            for key, action in SHORTCUTS.items():  # also in viser's command palette (ctrl+K), with the key beside each
                gui.add_command(action, hotkey=key, description=f"key: {key}").on_trigger(lambda _, action=action: self._control(action))
            # the steps run so far, to look back at without simulating again; "step" and "play" go on from the last
            self.timeline = gui.add_slider("timeline (step)", min=0, max=max(1, self.experiment.task.trial_steps), step=1,
                                           initial_value=0)
            self.timeline.on_update(lambda _: self._look_back(int(self.timeline.value)))
            self.speed = gui.add_slider("speed (x real time)", min=0.1, max=10.0, step=0.1, initial_value=1.0)
            self.speed.on_update(lambda _: setattr(self.live, "speed", self.speed.value) if self.live else None)
            self.status = gui.add_markdown("loading...")
            self.events_text = gui.add_markdown("")
        with gui.add_folder("Network"):
            self.drawing = gui.add_html("")
            self.changes = gui.add_markdown("no lesions or clamps")
        with gui.add_folder("Lesions and mixer", expand_by_default=False):
            self.neuron_controls = {}
            for label, name in network_view.neuron_names(self.network).items():
                mode = gui.add_dropdown(name, MODES, initial_value="free")
                value = gui.add_slider(f"{label} output", min=0.0, max=1.0, step=0.01, initial_value=0.5)
                mode.on_update(lambda _, name=label: self._set_neuron(name))
                value.on_update(lambda _, name=label: self._set_neuron(name))
                self.neuron_controls[label] = (mode, value)
        self.monitor_folder, self.monitor = gui.add_folder("Neurons monitor"), {}
        self.curves_folder, self.curves = gui.add_folder("Curves"), None
        with gui.add_folder("Post-evaluate"):
            gui.add_button("post-evaluate with these lesions and clamps").on_click(lambda _: self._post_evaluate())
            self.evaluated = gui.add_markdown("")
        with gui.add_folder("Configuration", expand_by_default=False):
            gui.add_html(config_table(self.record.config))
        self._draw_curves()

    # -- controls --------------------------------------------------------------------------
    def load(self) -> None:
        """(Re)start the chosen individual on the chosen trial, paused before its first step."""
        self.loads += 1  # frames of the trial being closed, or of any before, are no longer shown
        if self.live is not None:
            self.live.close()
        self.live = None
        genome, generation = self.chosen()
        trials, curriculum = self._trials_of(generation, self.trial_set.value)
        count = len(next(iter(trials.values())))
        trial = int(self.trial.value) % count
        self.trial.value = trial
        self.trace, self.events, self.trials_count = [], [], count
        # the grasp's post-evaluation runs its balls a second time, the table lowered before it goes
        self.trial_note = ", the table lowered first" if np.asarray(trials.get("lowering_steps", [0] * count))[trial] > 0 else ""
        self.scene.frame_next_state()  # the camera frames this trial's ball or target
        self.live = LiveTrial(self.experiment, genome, trials, trial, curriculum,
                              on_frame=lambda frame, load=self.loads: self._show(frame, load))
        self.live.speed = self.speed.value
        self.changes.content = self.describe_changes()  # the command line names the individual loaded

    def _control(self, action: str) -> None:
        live = self.live
        if action == "play or pause":
            action = "pause" if live.playing else "play"
        if action == "play":
            live.play()
        elif action == "pause":
            live.pause()
        elif action == "step":
            live.step()
        elif action == "step back":
            self._look_back(max(0, self.shown_step - 1))
        elif action == "next trial":
            self.trial.value = (int(self.trial.value) + 1) % self.trials_count
            self.load()
        elif action == "restart":
            self.load()

    def _set_neuron(self, label: str) -> None:
        mode, value = (control.value for control in self.neuron_controls[label])
        if mode == "free":
            self.clamp.pop(label, None)
        else:
            self.clamp[label] = 0.0 if mode == "lesion" else float(value)
        self.network.set_clamp(dict(self.clamp))
        self.changes.content = self.describe_changes()

    def describe_changes(self) -> str:
        lesions = [k for k, v in self.clamp.items() if v == 0.0]
        drives = {k: v for k, v in self.clamp.items() if v != 0.0}
        words = ([f"lesioned: {', '.join(lesions)}"] if lesions else []) + \
                ([f"driven: {', '.join(f'{k} = {v:.2f}' for k, v in drives.items())}"] if drives else [])
        flags = [f"test.lesion=[{','.join(lesions)}]"] if lesions else []
        flags += ["'test.clamp={" + ",".join(f"{k}:{v:g}" for k, v in drives.items()) + "}'"] if drives else []
        cfg = self.record.config
        command = f"python -m farsa +robot={cfg.robot.name} +task={cfg.task.name} action=test test.run={self.run_dir}"
        return ("; ".join(words) or "no lesions or clamps") + f"  \non the command line: `{' '.join([command, *self.genome_flag(), *flags])}`"

    def genome_flag(self) -> list[str]:
        """test.genome for the individual on screen, so that the command tests what the page shows."""
        label = self.pick.value
        if label.startswith("elite of cell "):
            return ["test.cell=" + label.split("[")[1].split("]")[0].replace(" ", "").join("[]")]
        if label.startswith("final candidate "):
            return [f"test.genome=candidate:{label.split()[2]}"]
        if label.startswith("generation "):
            return [f"test.genome=generation:{label.split()[1]}"]
        return ["test.genome=result"] if self.clamp else []  # unclamped, action=test selects the same genome again

    # -- what the page shows -----------------------------------------------------------------
    def _show(self, frame, load: int) -> None:
        """A new step of the live trial (from its worker thread)."""
        if load != self.loads:
            return  # a closed trial's last words
        previous = self.live.frames[-2] if self.live is not None and len(self.live.frames) > 1 else None
        self.events += trial_events(previous, frame, self.robot_bodies, self.experiment.task.verdict_step())
        self.trace.append(np.concatenate([frame.sensors, frame.hidden, frame.motors]))
        live = self.live  # None while the trial is being made: it starts paused
        finished, playing = (live.finished, live.playing) if live is not None else (False, False)
        now = time.monotonic()
        if now - self.last_drawn < 0.05 and not finished and playing:
            return  # the page redraws at most 20 times a second
        self.last_drawn = now
        self._display(frame, "finished" if finished else "playing" if playing else "paused")
        if now - self.last_charted >= 0.5 or finished or not playing:  # the whole trace goes each time: twice a second
            self.last_charted = now
            self._draw_monitor()

    def _look_back(self, step: int) -> None:
        """Show a step already run (timeline, step back): the scene, terms and network as they were."""
        frames = self.live.frames if self.live is not None else []
        shown = next((f for f in frames if f.step + 1 == step), None)
        if shown is not None and step != self.shown_step:
            self._display(shown, "looking back" if shown is not frames[-1] else "paused")

    def _display(self, frame, state: str) -> None:
        self.shown_step = frame.step + 1
        if self.timeline.max != self.experiment.task.trial_steps:  # a post-evaluation trial holds longer
            self.timeline.max = self.experiment.task.trial_steps
        if int(self.timeline.value) != self.shown_step:
            self.timeline.value = self.shown_step
        self.scene.update(frame.qpos, frame.mocap_pos)
        self.scene.show_contacts(frame.contacts)
        fitness = "n/a" if frame.fitness is None else f"{frame.fitness:.4g}"
        terms = ", ".join(f"{k} {v:.3g}" for k, v in frame.terms.items())
        if frame.step < self.experiment.task.verdict_step():
            terms = f"were the trial to end here: {terms}"
        outputs = "".join(f"{name}: {value:.3f}  \n" for name, value in frame.outputs.items())  # hand_extension
        self.status.content = (f"**step {frame.step + 1} of {self.experiment.task.trial_steps}** ({state}), "
                               f"trial {int(self.trial.value)} of 0..{self.trials_count - 1}{self.trial_note}  \nfitness so far: **{fitness}**  \n"
                               f"{terms}  \ntouching: {touching(frame.contacts)}  \n{outputs}"
                               f"motors: {' '.join(f'{m:.3f}' for m in frame.motors)}")
        self.events_text.content = "events: " + ("; ".join(self.events) if self.events else "none yet")
        drawing = network_view.svg(self.network, frame.sensors, frame.hidden, frame.motors, self.clamp)
        self.drawing.content = f'<div style="overflow-x: auto">{drawing}</div>'  # whole names: wider than the panel

    def _draw_monitor(self) -> None:
        """Small multiples: the sensors', the hidden neurons' and the motors' outputs over the trial, one
        chart a layer, each trace under the neuron's name."""
        import viser.uplot as uplot

        values = np.array(self.trace)
        names = list(network_view.neuron_names(self.network).values())
        n_in, n_out = self.network.n_in, self.network.n_out
        layers = {"sensors": (0, n_in), "hidden neurons": (n_in, values.shape[1] - n_out), "motors": (values.shape[1] - n_out,
                                                                                                      values.shape[1])}
        steps = np.arange(len(values), dtype=float)
        for layer, (first, end) in layers.items():
            if end <= first:
                continue
            data = (steps,) + tuple(values[:, k] for k in range(first, end))
            series = (uplot.Series(label="step"),) + tuple(uplot.Series(label=names[k], stroke=_colour(k - first), width=1)
                                                          for k in range(first, end))
            self.monitor[layer] = self._plot(self.monitor.get(layer), self.monitor_folder, data, series, layer, "control step",
                                             "output")

    def _draw_curves(self) -> None:
        """The run's best and mean per generation; for a sweep, each condition's best, mean +- std over its seeds."""
        import viser.uplot as uplot

        if self.sweep_dir is None:
            table = self.record.generations
            data = (table["generation"].to_numpy(float) + 1, table["best"].to_numpy(float), table["mean"].to_numpy(float))
            series = (uplot.Series(label="generation"), uplot.Series(label="best", stroke="#2b6cd4", width=2),
                      uplot.Series(label="mean", stroke="#888", width=1, dash=(4, 4)))
            title = "best and mean fitness"
        else:
            from ..analysis import open_sweep
            from ..analysis.fitness import condition_curves

            curves = condition_curves(open_sweep(self.sweep_dir).runs.values())
            length = min(len(c["generation"]) for c in curves.values())
            columns, series = [np.arange(1, length + 1, dtype=float)], [uplot.Series(label="generation")]
            for k, (name, curve) in enumerate(curves.items()):
                best = curve["best"][:, :length]
                for part, values, width in (("", best.mean(axis=0), 2), (" - std", best.mean(axis=0) - best.std(axis=0), 1),
                                            (" + std", best.mean(axis=0) + best.std(axis=0), 1)):
                    columns.append(values)
                    series.append(uplot.Series(label=f"{name}{part}", stroke=_colour(k), width=width))
            data, series, title = tuple(columns), tuple(series), f"best fitness per condition, mean +- std over seeds"
        self.curves = self._plot(self.curves, self.curves_folder, data, series, title, "generation", "fitness")

    def _plot(self, handle, folder, data, series, title: str, x_label: str, y_label: str):
        """A chart of numbers (not clock times) against steps or generations, its axes labelled; redrawn in
        place while its series stay the same."""
        if handle is not None and len(handle.series) == len(series):
            handle.data = data
            return handle
        if handle is not None:
            handle.remove()
        with folder:
            return self.server.gui.add_uplot(data, series, title=title, aspect=1.6, scales={"x": {"time": False}},
                                             axes=({"label": x_label}, {"label": y_label}))

    def _follow_the_run(self) -> None:
        """Read the log again every few seconds: a run still evolving grows its curves."""
        seen, sizes = len(self.record.best), None
        while True:
            time.sleep(3.0)
            now = [(p.name, p.stat().st_size) for p in log_parts(self.run_dir)]
            if now == sizes:
                continue  # nothing written since the last look
            sizes = now
            try:
                record = RunRecord(self.run_dir)
            except FarsaError:
                continue
            if len(record.best) != seen:
                seen, self.record = len(record.best), record
                self._draw_curves()
                self.pick.options = tuple(self.individuals())

    def _post_evaluate(self) -> None:
        """Post-evaluate the individual on screen as it is (the run's result: the genome its post-evaluation
        logged, never selected again), intact and with the current lesions and clamps side by side; the
        lesioned one logged as action=test logs it, under <run>/workbench/<time>/."""
        genome, _ = self.chosen()
        clamp = dict(self.clamp)
        runs = [("intact", {})] + ([("with " + self.describe_changes().split("  ")[0], clamp)] if clamp else [])
        reports = []
        for k, (name, fix) in enumerate(runs):
            self.evaluated.content = f"post-evaluating {name} ({k + 1} of {len(runs)})..."
            experiment = rebuild(self.record, clamp=fix)
            reports.append((name, experiment.post_evaluate(genome) | {"genome": [float(x) for x in genome]}, experiment))
        _, report, experiment = reports[-1]
        out = self.run_dir / "workbench" / datetime.datetime.now().strftime("%Y-%m-%d_%H-%M-%S")
        out.mkdir(parents=True, exist_ok=True)
        changes = [f"test.run={self.run_dir}", f"individual={self.pick.value}"] + ([f"clamp={clamp}"] if clamp else [])
        write_test_log(out, experiment, changes, self.record, report, None, clamp)
        headline = self.experiment.task.headline
        lines = []
        for name, each, _ in reports:
            beside = "".join(f", {k} {v:.4g}" for k, v in each.items()
                             if k.endswith("_rate") and k != headline and isinstance(v, float))  # the stricter measures
            lines.append(f"{name}: **{headline} {each[headline]:.4g}**{beside}, fitness {each['fitness']:.4g}")
        self.evaluated.content = ("  \n".join(lines) + f"  \n({self.pick.value}; logged in `{out}`)\n\n"
                                  + tables(report, markdown=True))


def config_table(cfg) -> str:
    """The run's resolved config as an HTML table that scrolls within the panel: each key, its value, its
    type, the rule it must meet where a component checks it, and its help (the shipped YAML's comment),
    every text escaped (a help's "<run dir>" is text, not a tag)."""
    from html import escape

    from omegaconf import OmegaConf

    from ..config import key_help
    from ..errors import RULES  # filled as the run's components checked their settings (rebuild, above)

    helps = key_help(cfg)
    rows = []

    def row(cells, bold=False):
        cells = [f"<b>{escape(c)}</b>" if bold and c else escape(c) for c in cells]
        rows.append("<tr>" + "".join(f'<td style="{CELL}">{c}</td>' for c in cells) + "</tr>")

    def walk(tree, prefix):
        for key, value in tree.items():
            name = f"{prefix}{key}"
            if isinstance(value, dict) and value:
                if name in helps:
                    row([name, "", "", "", helps[name]], bold=True)
                walk(value, f"{name}.")
            else:
                shown = str(value)
                shown = shown if len(shown) < 60 else shown[:57] + "..."
                row([name, shown, type(value).__name__, RULES.get(name, ""), helps.get(name, "")])

    walk(OmegaConf.to_container(cfg, resolve=True), "")
    head = "".join(f'<th style="{CELL}">{h}</th>' for h in ("key", "value", "type", "must be", "help"))
    return (f'<div style="max-height: 60vh; overflow: auto"><table style="font-size: 11px; border-collapse: collapse">'
            f"<tr>{head}</tr>{''.join(rows)}</table></div>")


CELL = "border-bottom: 1px solid #ddd; padding: 2px 4px; vertical-align: top; overflow-wrap: anywhere"


def trial_events(previous, frame, robot: set[str], verdict_step: int = 0) -> list[str]:
    """What happened at this step, against the one before: the robot's first touch of each body, a prop the
    task moved (the grasp's table taken away), the hand closing or opening past half open, a term that switched on (the ball lost; from the task's
    verdict step on, the trial a success, the ball lifted or braced against the robot's body: before it
    they only say what an end there would give, a ball resting on the table under a finger "held")."""
    if previous is None:
        return []
    found, step = [], frame.step + 1

    def robot_touches(f) -> set[str]:
        return {other for a, b, *_ in f.contacts for mine, other in ((a, b), (b, a)) if mine in robot and other not in robot}

    for body in sorted(robot_touches(frame) - robot_touches(previous)):
        found.append(f"step {step}: the hand touches the {body}")
    if previous.mocap_pos.shape == frame.mocap_pos.shape and np.abs(frame.mocap_pos - previous.mocap_pos).max(initial=0) > 0.05:
        found.append(f"step {step}: the task moves a prop (the table goes, or a new target)")
    opening = frame.outputs.get("hand_extension"), previous.outputs.get("hand_extension")
    if None not in opening and (opening[0] < 0.5) != (opening[1] < 0.5):  # across half open, either way
        found.append(f"step {step}: the hand {'closes' if opening[0] < 0.5 else 'opens'}")
    for term in ("lost", "success", "lifted", "braced"):  # braced: in the hand but pressed on the robot's body
        decided = term == "lost" or frame.step >= verdict_step
        before = previous.terms.get(term, 0.0) if previous.step >= verdict_step or term == "lost" else 0.0
        if decided and frame.terms.get(term, 0.0) > 0.5 >= before:
            found.append(f"step {step}: {term}")
    return found


def touching(contacts: list) -> str:
    """What touches what, each pair once with its summed normal force: 'ball-table 0.41 N, ...'."""
    pairs = {}
    for first, second, _, _, force in contacts:
        key = " - ".join(sorted((first, second)))
        pairs[key] = pairs.get(key, 0.0) + force
    return ", ".join(f"{pair} {force:.2f} N" for pair, force in sorted(pairs.items())) or "nothing"


def _colour(k: int) -> str:
    return ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
            "#17becf"][k % 10]
