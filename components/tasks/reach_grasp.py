"""Reaching, grasping and lifting a ball with the iCub's right hand (Massera et al. 2014, section 5).

Each trial puts a red ball at random inside one of four 4 cm squares on a table, runs
300 control steps of 50 ms (15 s), then removes the table for 10 more steps to see whether
the ball is held. A trial whose ball is lost (fallen off the table, or rolled out of reach)
ends there: what its fitness terms accumulated is frozen, and D and G are 0 (a full trial
ends with that ball on the floor, where both are 0). The fitness is eqs. 4-11, per trial

    F_t = 0.3 D + 0.2 T + 0.2 O C + 0.3 Q + G,   F = sum_t F_t,

with D = exp(-5 d) (d: palm centre to ball surface at step 300), T = min(n / 10, 1) (n:
steps with palm contact), O the mean finger extension up to the first palm contact
(step n0), C = sum_{s=nc}^{300} (1 - E_s) / (300 - nc) from the fifth palm contact (step
nc; 0 if none), Q = min(f / 4, 1) (f: most fingers touching the ball at once), and G
from the ball's vertical displacement o_z after the table is removed (metres).
Contacts with the ball are read from MuJoCo contact sensors, so pressing the table
does not count. The trial count follows the paper's curriculum.

The post-evaluation keeps the table away for `long_hold_steps` (5 s) and reports, beside
the paper's success (held after its 10 steps), the ball still held at the end of the long
hold and the ball lifted above its start, and the same balls held with the table lowered for
a second before it goes (an arm wound up against the table springs when it vanishes, and can
throw the ball into the palm: lowered, it follows the table down); by area, where the palm
ended and what the ball touched (fingers, palm, arm, body), so an area-blind sweep or a pocket
that is not a grasp shows.
A ball that the hand presses against the robot's own body (its upper arm, its trunk, its hips:
anything outside `arm_body`'s subtree, the forearm, wrist and hand) is braced, not held: it
counts in none of the rates.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Dict, List

import mujoco
import numpy as np

from farsa.interfaces import Task, TaskConfig, WithDescriptors, WithObjectives, WithTeacher
from farsa.errors import FarsaError, closest
from farsa.registry import register
from farsa.ranges import ranged

COMPONENTS = ("D", "T", "O", "C", "Q", "G")


@dataclasses.dataclass
class CurriculumConfig:
    trials: List[int] = ranged(factory=lambda: [4, 8, 12, 16, 20, 24, 28], ge=1, le=100000)  # trials per individual at each level
    # success rate an individual must reach to move from trials[i] to trials[i + 1]
    advance_at: List[float] = ranged(factory=lambda: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0], ge=0, le=1)


@dataclasses.dataclass
class ReachGraspConfig(TaskConfig):
    name: str = "reach_grasp"
    trial_steps: int = ranged(300, ge=1, le=1000000)
    hold_steps: int = ranged(10, ge=0, le=100000)  # with the table removed
    long_hold_steps: int = ranged(100, ge=0, le=100000)  # the post-evaluation's stricter test: still held 5 s after the table went
    post_evaluation_trials: int = ranged(100, ge=1, le=100000)  # balls of the final test, the areas in turn
    ball_radius: float = ranged(0.03, gt=0, le=1)  # m
    ball_mass: float = ranged(0.05, gt=0, le=100)  # kg
    # sliding, torsional, rolling friction of the ball and of the table; the hand's own
    # (robot.hand_friction, at a higher priority) rules the hand's contacts with the ball
    ball_friction: List[float] = ranged(factory=lambda: [1.0, 0.005, 0.0001], ge=0, le=10, length=3)
    table_friction: List[float] = ranged(factory=lambda: [1.0, 0.005, 0.0001], ge=0, le=10, length=3)
    table_top: float = ranged(-0.05, ge=-10, le=10)  # m, in the robot's root frame
    table_centre: List[float] = ranged(factory=lambda: [-0.36, 0.0], ge=-10, le=10, length=2)  # x, y, m
    table_half_size: List[float] = ranged(factory=lambda: [0.18, 0.2, 0.02], gt=0, le=10, length=3)  # m
    # centres of the four ball areas: 25 and 35 cm ahead, and 10 cm left and right at 30 cm
    areas: List[List[float]] = ranged(factory=lambda: [[-0.25, 0.0], [-0.35, 0.0], [-0.30, -0.10], [-0.30, 0.10]], ge=-10, le=10, rows=2)
    area_side: float = ranged(0.04, ge=0, le=10)  # m: each area a square this wide, the ball at random inside
    hand_site: str = "r_palm"  # the palm centre, for D and the palm's end
    palm_geom: str = "r_palm_geom"  # the palm's geom, whose contacts with the ball are T's
    # the hand's side of the arm: a ball that touches anything else of the robot (the upper arm,
    # the trunk, the hips) is braced, not held
    arm_body: str = "r_forearm"
    digits: Dict[str, str] = dataclasses.field(default_factory=dict)  # digit -> its first phalanx body
    success_drop: float = ranged(0.05, gt=0, le=10)  # m: a held ball has fallen less than this after the table went
    # 0: the table goes at once (the paper's); N: it is first lowered at table_lowering_speed for N
    # steps, so that an arm pressed on it follows it down instead of springing (a stricter hold test)
    table_lowering_steps: int = ranged(0, ge=0, le=100000)
    table_lowering_speed: float = ranged(0.2, gt=0, le=100)  # m/s
    # the post-evaluation's fourth figure: the same balls again, the table lowered this many steps
    # before it goes, then held the long hold (0: not run). An arm wound up against the table
    # springs when it vanishes and can throw the ball into the palm; lowered, it follows it down.
    post_evaluation_lowering_steps: int = ranged(20, ge=0, le=100000)
    # a ball is lost (its trial ends early) once this far below its start (off the table: G and
    # success are 0 whatever follows), or this far beyond the ball areas' squares on the table
    lost_drop: float = ranged(0.1, gt=0, le=100)  # m
    lost_beyond: float = ranged(0.15, gt=0, le=100)  # m
    end_lost_trials: bool = True  # a lost ball ends its trial (its terms frozen, D and G 0)
    curriculum: CurriculumConfig = dataclasses.field(default_factory=CurriculumConfig)
    sensors: List[Any] = dataclasses.field(default_factory=list)  # the devices, in the network's input order
    actuators: List[Any] = dataclasses.field(default_factory=list)  # and in its output order


@register("task", "reach_grasp")
class ReachGrasp(Task, WithTeacher, WithObjectives, WithDescriptors):
    Config = ReachGraspConfig
    worst_trial_fitness = 0.0
    fields = ("sensordata",)

    def __init__(self, cfg):
        super().__init__(cfg)
        levels = cfg.curriculum
        if len(levels.advance_at) != len(levels.trials) - 1:
            raise FarsaError("task.curriculum.advance_at needs one rate per step between task.curriculum.trials")
        self.steps, self.trial_steps = cfg.trial_steps, cfg.trial_steps + cfg.hold_steps
        self.long_hold_extra = 0  # steps beyond the paper's hold in the trials being run (the post-evaluation's)
        self.long_hold = 0  # the long test's steps without the table, in trials that have one
        # read every step (a config lookup costs more than the test): the hold, and when a ball is lost
        self.hold_steps, self.end_lost_trials = cfg.hold_steps, cfg.end_lost_trials
        self.lost_drop, self.lost_beyond, self.area_half_side = cfg.lost_drop, cfg.lost_beyond, cfg.area_side / 2
        self.areas = np.asarray(cfg.areas, dtype=float)

    @property
    def trial_steps(self) -> int:
        """Control steps of a whole trial: the paper's, and the long hold's extra in a post-evaluation."""
        return self._trial_steps + self.long_hold_extra

    @trial_steps.setter
    def trial_steps(self, steps: int) -> None:
        self._trial_steps = steps

    def trials(self, curriculum: dict) -> int:
        return self.cfg.curriculum.trials[curriculum["curriculum_level"]]

    # -- what the compiler asks -------------------------------------------------------
    def devices(self):
        return list(self.cfg.sensors), list(self.cfg.actuators)

    def required_sites(self) -> list[str]:
        return [self.cfg.hand_site]

    def build(self, world) -> None:
        c = self.cfg
        table = world.arena.worldbody.add("body", name="table", mocap=True,
                                          pos=[*c.table_centre, c.table_top - c.table_half_size[2]])
        table.add("geom", name="table", type="box", size=list(c.table_half_size), rgba=[0.6, 0.45, 0.3, 1],
                  contype=3, conaffinity=3, friction=list(c.table_friction))
        ball = world.arena.worldbody.add("body", name="ball", pos=[*c.areas[0], c.table_top + c.ball_radius])
        ball.add("freejoint", name="ball")
        ball.add("geom", name="ball", type="sphere", size=[c.ball_radius], mass=c.ball_mass, rgba=[0.9, 0.1, 0.1, 1],
                 contype=3, conaffinity=3, condim=3, friction=list(c.ball_friction), solref=[0.01, 1],
                 solimp=[0.95, 0.99, 0.001])
        ball.add("site", name="ball", size=[0.005])

    def build_spec(self, spec: mujoco.MjSpec, qualified) -> None:
        """Contact sensors between the hand's parts and the ball (dm_control's MJCF has none)."""
        named = [("palm_geom", self.cfg.palm_geom, spec.geom, spec.geoms), ("arm_body", self.cfg.arm_body, spec.body, spec.bodies)]
        named += [(f"digits.{digit}", body, spec.body, spec.bodies) for digit, body in self.cfg.digits.items()]
        for key, name, find, every in named:
            if find(qualified(name)) is None:
                robot = [part.name.split("/")[-1] for part in every if part.name.startswith(qualified(""))]
                raise FarsaError(f"task.{key}={name}: the robot has no such {'geom' if find == spec.geom else 'body'}"
                                 f"{closest(name, robot)}")
        found = [1, 0, 1]  # data "found", no reduction, one slot: the number of contacts
        spec.add_sensor(name="ball_palm_contact", type=mujoco.mjtSensor.mjSENS_CONTACT,
                        objtype=mujoco.mjtObj.mjOBJ_GEOM, objname=qualified(self.cfg.palm_geom),
                        reftype=mujoco.mjtObj.mjOBJ_BODY, refname="ball", intprm=found)
        for digit, body in self.cfg.digits.items():
            spec.add_sensor(name=f"ball_{digit}_contact", type=mujoco.mjtSensor.mjSENS_CONTACT,
                            objtype=mujoco.mjtObj.mjOBJ_XBODY, objname=qualified(body),
                            reftype=mujoco.mjtObj.mjOBJ_BODY, refname="ball", intprm=found)
        # every contact of the ball, and those with the table: the rest are the arm's
        spec.add_sensor(name="ball_any_contact", type=mujoco.mjtSensor.mjSENS_CONTACT,
                        objtype=mujoco.mjtObj.mjOBJ_BODY, objname="ball", intprm=found)
        spec.add_sensor(name="ball_table_contact", type=mujoco.mjtSensor.mjSENS_CONTACT,
                        objtype=mujoco.mjtObj.mjOBJ_GEOM, objname="table",
                        reftype=mujoco.mjtObj.mjOBJ_BODY, refname="ball", intprm=found)
        spec.add_sensor(name="ball_arm_contact", type=mujoco.mjtSensor.mjSENS_CONTACT,  # the whole arm, hand included
                        objtype=mujoco.mjtObj.mjOBJ_XBODY, objname=qualified(self.cfg.arm_body),
                        reftype=mujoco.mjtObj.mjOBJ_BODY, refname="ball", intprm=found)

    def bind(self, world) -> None:
        self.world = world  # the scripted controller's look-ups
        model = world.model
        self.hand_site = model.site(world.qualified(self.cfg.hand_site)).id
        self.ball_site = model.site("ball").id
        self.ball_qpos = model.joint("ball").qposadr[0]
        self.table_mocap = model.body("table").mocapid[0]
        self.table_pos = np.array([*self.cfg.table_centre, self.cfg.table_top - self.cfg.table_half_size[2]])
        self.palm_adr = model.sensor("ball_palm_contact").adr[0]
        self.digit_adr = np.array([model.sensor(f"ball_{d}_contact").adr[0] for d in self.cfg.digits])
        self.any_adr, self.table_adr = model.sensor("ball_any_contact").adr[0], model.sensor("ball_table_contact").adr[0]
        self.arm_adr = model.sensor("ball_arm_contact").adr[0]
        self.extension = world.reading("hand_extension", "task reach_grasp (finger extension, eqs. 6-7)",
                                       ": add a hand_flexion actuator")

    # -- trials -------------------------------------------------------------------------
    def area_of_trial(self, count: int) -> np.ndarray:
        """Which area each of count trials uses: the areas in turn, so each gets its share."""
        return np.arange(count) % len(self.areas)

    def ball_positions(self, rng: np.random.Generator, count: int) -> np.ndarray:
        """count ball centres on the table, in the areas in turn, each at random in its square."""
        c = self.cfg
        area = self.areas[self.area_of_trial(count)]
        xy = area + rng.uniform(-c.area_side / 2, c.area_side / 2, size=(count, 2))
        return np.column_stack([xy, np.full(count, c.table_top + c.ball_radius)])

    def training_trials(self, rng: np.random.Generator, curriculum: dict) -> dict:
        return {"ball": self.ball_positions(rng, self.trials(curriculum))}

    def selection_trials(self, rng: np.random.Generator, curriculum: dict, rank_by: str | None = None) -> dict:
        """As many balls as the curriculum's last level (28), whatever level the run reached; held
        for the long hold where the candidates are ranked by it."""
        balls = self.ball_positions(rng, max(self.cfg.curriculum.trials))
        long_hold = {"hold_steps": np.full(len(balls), max(self.cfg.hold_steps, self.cfg.long_hold_steps))}
        return {"ball": balls} | (long_hold if rank_by == "held_long_rate" else {})

    def post_evaluation_trials(self) -> dict:
        """The 100 balls, each held for the long hold (the paper's success is read on the way), and
        the same balls again with the table lowered first (post_evaluation_lowering_steps)."""
        c = self.cfg
        balls = self.ball_positions(np.random.default_rng(2014), c.post_evaluation_trials)
        passes = 2 if c.post_evaluation_lowering_steps and not c.table_lowering_steps else 1
        lowering = np.repeat([c.table_lowering_steps, c.post_evaluation_lowering_steps][:passes], len(balls))
        return {"ball": np.tile(balls, (passes, 1)), "hold_steps": np.full(len(lowering), max(c.hold_steps, c.long_hold_steps)),
                "lowering_steps": lowering, "retest": np.repeat(np.arange(passes), len(balls))}

    def reset(self, sim, trials: dict, individuals: int) -> None:
        hold = int(np.max(trials["hold_steps"])) if "hold_steps" in trials else self.cfg.hold_steps
        lowering = np.asarray(trials.get("lowering_steps", np.full(len(trials["ball"]), self.cfg.table_lowering_steps)), dtype=int)
        self.long_hold_extra = max(0, hold + int(lowering.max(initial=0)) - self.cfg.hold_steps)
        self.long_hold = hold if hold > self.cfg.hold_steps else 0  # steps without the table at the long test
        balls = np.tile(trials["ball"], (individuals, 1))
        self.lowering = np.tile(lowering, individuals)
        self.gone_at = self.steps - 1 + self.lowering  # the step at which each trial's table goes
        # the post-evaluation's second pass (a trial's own flag: an evaluator may split the trials)
        self.retest = np.tile(trials["retest"], individuals) if "retest" in trials else None
        sim.qpos[:, self.ball_qpos:self.ball_qpos + 3] = balls
        sim.qpos[:, self.ball_qpos + 3:self.ball_qpos + 7] = [1, 0, 0, 0]
        sim.mocap_pos[:, self.table_mocap] = self.table_pos
        n, steps = len(balls), self.cfg.trial_steps
        self.start_z = balls[:, 2].copy()
        self.extension_steps = np.zeros((n, steps))
        self.palm_contact = np.zeros((n, steps), dtype=bool)
        self.digits_touching = np.zeros((n, steps), dtype=np.int8)
        self.distance = np.full(n, np.inf)  # D counts from the end-of-trial measurement: 0 before it
        self.lost = np.zeros(n, dtype=bool)
        self.palm_end = np.full((n, 3), np.nan)  # where the palm was when the table went
        self.touched_end = None  # which parts touched the ball then
        # (o_z, touching by part) after the paper's hold and after the long one, each trial at its own step
        self.paper_test, self.long_test = self._no_state(n), self._no_state(n)

    def step(self, sim, step: int) -> None:
        if step < self.steps:
            sensordata = sim.field("sensordata")
            self.extension_steps[:, step] = self.extension(sim)
            self.palm_contact[:, step] = sensordata[:, self.palm_adr] > 0
            self.digits_touching[:, step] = (sensordata[:, self.digit_adr] > 0).sum(axis=1)
        if step == self.steps - 1:
            gap = sim.site_xpos[:, self.hand_site] - sim.site_xpos[:, self.ball_site]
            self.distance = np.maximum(np.linalg.norm(gap, axis=1) - self.cfg.ball_radius, 0.0)
            self.palm_end = sim.site_xpos[:, self.hand_site].copy()
            self.touched_end = self._ball_state(sim)[1]
        if step >= self.steps - 1:
            lowered = (step < self.gone_at) & (self.lowering > 0)
            if lowered.any():
                sim.mocap_pos[lowered, self.table_mocap, 2] -= self.cfg.table_lowering_speed / self.cfg.control_hz
            sim.mocap_pos[step == self.gone_at, self.table_mocap, 2] -= 10.0  # the table goes away
            self._record(sim, self.paper_test, step == self.gone_at + self.hold_steps)
            if self.long_hold:
                self._record(sim, self.long_test, step == self.gone_at + self.long_hold)

    @staticmethod
    def _no_state(n: int) -> tuple[np.ndarray, dict]:
        return np.full(n, np.nan), {part: np.zeros(n, dtype=bool) for part in ("fingers", "palm", "arm", "body")}

    def _record(self, sim, state: tuple, due: np.ndarray) -> None:
        """Write the ball's state (_ball_state) into `state` for the trials `due` at this step."""
        if due.any():
            o_z, touched = self._ball_state(sim)
            state[0][due] = o_z[due]
            for part, value in touched.items():
                state[1][part][due] = value[due]

    def _state_or_now(self, sim, state: tuple) -> tuple[np.ndarray, dict]:
        """A recorded state, with the ball's state now for the trials that ended before their test."""
        missed = np.isnan(state[0])
        if missed.any():
            self._record(sim, state, missed)
        return state

    def _ball_state(self, sim) -> tuple[np.ndarray, dict]:
        """The ball's fall since its start (m), and which parts touch it: fingers, palm, the rest of the
        arm, and the robot's body outside the arm (or anything else but the table)."""
        sensordata = sim.field("sensordata")
        fingers = (sensordata[:, self.digit_adr] > 0).any(axis=1)
        palm = sensordata[:, self.palm_adr] > 0
        arm = sensordata[:, self.arm_adr] - sensordata[:, self.palm_adr] - sensordata[:, self.digit_adr].sum(axis=1) > 0
        body = sensordata[:, self.any_adr] - sensordata[:, self.table_adr] - sensordata[:, self.arm_adr] > 0
        return sim.site_xpos[:, self.ball_site, 2] - self.start_z, {"fingers": fingers, "palm": palm, "arm": arm, "body": body}

    def _held(self, o_z, touched) -> np.ndarray:
        """Up (fallen less than success_drop), touched by the hand, not braced against the body, not lost."""
        return (o_z > -self.cfg.success_drop) & (touched["fingers"] | touched["palm"]) & ~touched["body"] & ~self.lost

    def _braced(self, o_z, touched) -> np.ndarray:
        """Up and touched by the hand, but pressed on the robot's body: what _held refuses."""
        return (o_z > -self.cfg.success_drop) & (touched["fingers"] | touched["palm"]) & touched["body"] & ~self.lost

    def still_running(self, sim, step: int) -> np.ndarray | None:
        """The trials whose ball is not lost; a lost one is frozen where it was lost."""
        if self.end_lost_trials and step < self.steps - 1:  # once the table is gone, a fall is the test
            ball = sim.site_xpos[:, self.ball_site]
            beyond = np.abs(ball[:, None, :2] - self.areas) - self.area_half_side  # per area, per axis, how far out
            out_of_reach = np.linalg.norm(np.maximum(beyond, 0.0), axis=2).min(axis=1) > self.lost_beyond
            self.lost |= (ball[:, 2] < self.start_z - self.lost_drop) | out_of_reach
        return np.flatnonzero(~self.lost) if self.lost.any() else None

    def score(self, sim, trials: dict, curriculum: dict) -> tuple[np.ndarray, dict]:
        o_z, touched = self._state_or_now(sim, self.paper_test)
        components = fitness_components(self.distance, self.palm_contact, self.extension_steps, self.digits_touching, o_z)
        # a lost ball ends the trial far from the hand (on the floor): D and G are 0, as in a full trial
        for term in ("D", "G"):
            components[term] = np.where(self.lost, 0.0, components[term])
        fitness = 0.3 * components["D"] + 0.2 * components["T"] + 0.2 * components["O"] * components["C"] \
            + 0.3 * components["Q"] + components["G"]
        held = self._held(o_z, touched)
        palm = self.palm_end
        details = components | {"success": held.astype(float), "lifted": (held & (o_z > 0)).astype(float),
                                "braced": self._braced(o_z, touched).astype(float),
                                "lost": self.lost.astype(float), "palm_x": palm[:, 0], "palm_y": palm[:, 1],
                                "palm_z": palm[:, 2]} \
            | {f"touch_{part}": (self.touched_end or touched)[part].astype(float) for part in touched}
        if self.long_hold:  # these trials had the long hold
            long_z, long_touched = self._state_or_now(sim, self.long_test)
            details["held_long"] = self._held(long_z, long_touched).astype(float)
            details["braced_long"] = self._braced(long_z, long_touched).astype(float)
        if self.retest is not None:
            details["retest"] = np.asarray(self.retest, dtype=float)
        return fitness, details

    # -- curriculum ---------------------------------------------------------------------
    def initial_curriculum(self) -> dict:
        return self._level(0)

    def _level(self, level: int) -> dict:
        return {"trials": self.cfg.curriculum.trials[level], "curriculum_level": level}

    def next_curriculum(self, curriculum: dict, fitness: np.ndarray, per_trial: np.ndarray, details: dict) -> dict:
        """Add trials as soon as one individual holds the ball in enough of its trials."""
        level = int(curriculum["curriculum_level"])
        if level >= len(self.cfg.curriculum.advance_at):
            return curriculum
        best_rate = float(details["success"].mean(axis=1).max())
        return self._level(level + 1) if best_rate >= self.cfg.curriculum.advance_at[level] - 1e-9 else curriculum

    def descriptor_space(self) -> list[tuple[str, float, float]]:
        """Where the palm ends over the table, on average over the trials: an area-blind sweep and a
        reach to each ball fall in different cells."""
        (cx, cy), (hx, hy) = self.cfg.table_centre, self.cfg.table_half_size[:2]
        return [("palm_x", cx - hx, cx + hx), ("palm_y", cy - hy, cy + hy)]

    def descriptors(self, per_trial: np.ndarray, details: dict) -> np.ndarray:
        return np.stack([details["palm_x"].mean(axis=1), details["palm_y"].mean(axis=1)], axis=1)

    def objectives(self, per_trial: np.ndarray, details: dict) -> dict[str, np.ndarray]:
        """Eq. 4's six terms, each a mean over the trials (an unstable trial scores 0 in each)."""
        stable = ~details["unstable"]
        return {k: np.where(stable, np.nan_to_num(details[k]), 0.0).mean(axis=1) for k in COMPONENTS}

    headline = "success_rate"
    ranking_figures = ("held_long_rate", "lifted_rate")

    def focus_sites(self) -> list[int]:
        return [self.hand_site, self.ball_site]

    def verdict_step(self) -> int:
        return self.steps + self.cfg.hold_steps - 1  # the paper's test: the table gone hold_steps

    def report(self, details: dict) -> dict:
        """The paper's success rate, with the long hold's and the lift's beside it, and by area:
        each rate, where the palm ended (its spread across areas: one place for all is area-blind)
        and what touched the ball when the table went."""
        if "retest" in details and details["retest"].any():  # the post-evaluation's second pass, the table lowered first
            lowered = details["retest"] > 0
            gentle = self.report({k: v[lowered] for k, v in details.items() if k != "retest"})
            report = self.report({k: v[~lowered] for k, v in details.items() if k != "retest"})
            rate = "held_long" if "held_long_rate" in gentle else "success"
            gentle_by_area = {row["area"]: row[f"{rate} %"] for row in gentle["by_area"]}
            for row in report["by_area"]:
                row["held lowered %"] = gentle_by_area.get(row["area"])
            at = list(report).index("lifted_rate") + 1  # the figure beside the other three
            return dict([*list(report.items())[:at], ("held_lowered_rate", gentle[f"{rate}_rate"]),
                         ("lowering_s", round(self.cfg.post_evaluation_lowering_steps / self.cfg.control_hz, 3)),
                         *list(report.items())[at:]])
        count = len(details["success"])
        area = self.area_of_trial(count)
        drawn = np.unique(area)  # fewer trials than areas: only those drawn
        long_hold = "held_long" in details
        rates = {"success": "success_rate"} | ({"held_long": "held_long_rate"} if long_hold else {}) | {"lifted": "lifted_rate"}
        by_area, palm_means = [], []
        for i in drawn:
            mine = area == i
            row = {"area": int(i), "trials": int(mine.sum())}
            row |= {f"{key.removesuffix('_rate')} %": round(100.0 * float(details[name][mine].mean()), 1)
                    for name, key in rates.items()}
            palm = np.stack([details[f"palm_{axis}"][mine] for axis in "xyz"], axis=1)
            palm = palm[np.isfinite(palm).all(axis=1)]  # an unstable trial has no palm to place
            palm_means += [palm.mean(axis=0)] if len(palm) else []
            row |= {f"palm {axis} cm": round(100.0 * float(palm[:, k].mean()), 1) if len(palm) else None
                    for k, axis in enumerate("xyz")}
            row |= {f"{part} touch %": round(100.0 * float(details[f"touch_{part}"][mine].mean()), 1)
                    for part in ("fingers", "palm", "arm", "body")}
            row |= {label: round(100.0 * float(details[name][mine].mean()), 1)
                    for name, label in (("braced", "braced %"), ("braced_long", "braced 5 s %")) if name in details}
            by_area.append(row)
        palm_means = np.array(palm_means).reshape(-1, 3)
        spread = float(np.max(np.linalg.norm(palm_means[:, None] - palm_means[None], axis=2))) if len(palm_means) > 1 else 0.0
        return {
            "trials": int(count),
            "success_rate": float(details["success"].mean()),
        } | ({"held_long_rate": float(details["held_long"].mean()),
              "long_hold_s": round(self.cfg.long_hold_steps / self.cfg.control_hz, 3)} if long_hold else {}) | {
            "lifted_rate": float(details["lifted"].mean()),
            "palm_spread_cm": round(100.0 * spread, 2),  # the largest distance between two areas' mean palm ends
            "success_percent_by_area": {f"area_{row['area']}": row["success %"] for row in by_area},
            "by_area": by_area,
        } | {f"mean_{k}": float(np.mean(details[k])) for k in COMPONENTS}

    def describe(self) -> dict:
        return {"name": self.name, "trial_steps": self.cfg.trial_steps, "hold_steps": self.cfg.hold_steps,
                "control_hz": self.cfg.control_hz, "trials": self.cfg.curriculum.trials[0], "areas": len(self.cfg.areas)}

    def scripted_controller(self, trials: dict, actuators: list):
        return scripted_grasp(self.world, self.cfg, actuators, trials["ball"])


def scripted_grasp(world, cfg, actuators: list, balls: np.ndarray, close_at: int = 150):
    """A non-evolved controller: reach above each ball palm-down, descend, close, lift.

    It drives the same actuators the network drives (torso, arm, hand; the neck stays
    still), with postures from inverse kinematics. Returns a controller for
    Experiment.evaluate, for the trials {"ball": balls}.
    """
    from farsa import inverse_kinematics

    model = world.model
    torso, arm = actuators[:2]
    joints = [world.qualified(j) for j in torso.cfg.joints + arm.cfg.joints]
    qpos_ids = [model.joint(j).qposadr[0] for j in joints]
    low, high = np.concatenate([torso.low, arm.low]), np.concatenate([torso.high, arm.high])
    palm, down = world.qualified(cfg.hand_site), np.array([0.0, 0.0, -1.0])
    radius = cfg.ball_radius
    width = sum(actuator.size for actuator in actuators)

    def posture(target):
        qpos, error = inverse_kinematics.solve(model, world.qpos0, palm, joints, target, down)
        if error > 1e-3:
            raise FarsaError(f"no palm-down posture reaches {np.round(target, 3).tolist()} (off by {error:.3f} m)")
        return (qpos[qpos_ids] - low) / (high - low)

    # above the ball, at its top, and lifted 12 cm, all palm-down
    plans = np.array([[posture(b + [0, 0, radius + h]) for h in (0.06, 0.002, 0.12)] for b in balls])

    def controller(step, inputs, sim):
        commands = np.full((len(inputs), width), 0.5)  # 0.5: the neck stays still
        phase = 0 if step < close_at - 60 else 1 if step < close_at + 40 else 2
        commands[:, :9] = plans[:, phase]
        commands[:, 9] = 0.0 if step < close_at else 1.0
        return commands

    return controller


def fitness_components(distance, palm_contact, extension, digits_touching, o_z) -> dict:
    """Eqs. 6-11 for B trials: distance (B,), per-step palm contact, extension and digit counts (B, 300)."""
    steps = palm_contact.shape[1]
    contacts_so_far = np.cumsum(palm_contact, axis=1)
    # n0, nc: the 1-based steps of the first and fifth palm contact, or 300 if there is none
    n0 = np.where(contacts_so_far[:, -1] >= 1, np.argmax(contacts_so_far >= 1, axis=1) + 1, steps)
    nc = np.where(contacts_so_far[:, -1] >= 5, np.argmax(contacts_so_far >= 5, axis=1) + 1, steps)
    s = np.arange(1, steps + 1)
    opening = np.where(s <= n0[:, None], extension, 0.0).sum(axis=1) / n0
    closing_sum = np.where(s >= nc[:, None], 1.0 - extension, 0.0).sum(axis=1)
    closing = np.where(nc != steps, closing_sum / np.maximum(steps - nc, 1), 0.0)
    lift = np.clip(0.5 + 0.5 * (o_z + 0.1) / 0.2, 0.0, 1.0)
    lift = np.where(o_z <= -0.1, 0.0, np.where(o_z >= 0.1, 1.0, lift))
    return {
        "D": np.exp(-5.0 * distance),
        "T": np.minimum(palm_contact.sum(axis=1) / 10.0, 1.0),
        "O": opening,
        "C": closing,
        "Q": np.minimum(digits_touching.max(axis=1) / 4.0, 1.0),
        "G": lift,
        "o_z": o_z,
        "n0": n0.astype(float),
        "nc": nc.astype(float),
    }
