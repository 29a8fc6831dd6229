"""Every shipped experiment as a Gymnasium environment, and its vector form over farsa's batch.

    import farsa.gym, gymnasium
    env = gymnasium.make("farsa/icub_reach-v0", overrides=["engine=dynamic"])
    envs = gymnasium.make_vec("farsa/icub_reach-v0", num_envs=1000)   # one batch, one call a step

- Observation: the network's inputs, every sensor's values within its bounds, [0, 1] but for joint
  angles pressed past a limit (a team's robots side by side).
- Action: the network's motor outputs, in [0, 1] (the same, robot by robot).
- Reward: the step's change in the task's trial score (Task.score of the trial so far), so an
  episode's rewards add up to the trial's fitness exactly.
- An episode is one trial, drawn as evolution draws its trials (Task.training_trials at the task's
  first curriculum level), or one of the post-evaluation set (trials="post_evaluation"). It ends
  where farsa's trial does: terminated at the task's early end (the reach's settling, the grasp's
  lost ball) or on turning unstable (scoring the task's worst), truncated at the trial's length.
- The vector form steps its simulations in lockstep. One that ends early idles, frozen, with
  reward 0, as farsa's batch leaves it, and reports terminated when the batch ends: at the trial's
  length, or once every simulation has ended. They then reset together on the next step
  (Gymnasium's next-step autoreset).
"""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .config import compose, groups
from .errors import FarsaError
from .experiment import Experiment

TRIAL_SETS = ("training", "post_evaluation")


class _Episodes:
    """n simulations of one experiment, each on its own trial, stepped together."""

    def __init__(self, experiment: str, n: int, overrides, trials: str, settings: dict):
        if trials not in TRIAL_SETS:
            raise FarsaError(f"trials={trials!r}: an episode's trial comes from {' | '.join(TRIAL_SETS)}")
        lines = [f"+experiment={experiment}", *overrides, *(f"{k.replace('__', '.')}={v}" for k, v in settings.items())]
        self.experiment = Experiment(compose(lines))
        self.task, self.rollout, self.team = self.experiment.task, self.experiment.rollout, self.experiment.team
        self.n, self.trial_set, self.curriculum = n, trials, self.task.initial_curriculum()
        self.sim = self.experiment.engine.start(self.experiment.model, n, self.experiment.fields)
        network = self.experiment.network
        self.inputs = np.zeros((n * self.team.robots, network.n_in))
        self.n_out = network.n_out
        bounds = np.array([sensor.bounds for sensor in self.experiment.sensors for _ in range(sensor.size)] * self.team.robots)
        self.observation_space = gymnasium.spaces.Box(bounds[:, 0], bounds[:, 1], dtype=np.float64)
        self.action_space = gymnasium.spaces.Box(0.0, 1.0, (self.team.robots * network.n_out,), np.float64)
        self.trials = None  # draw sets it, with the episode's step count, scores and ends

    def draw(self, rng: np.random.Generator, trial: int | None) -> np.ndarray:
        """Each simulation's trial number in its set: `trial` for all, else drawn (training) or in turn."""
        if self.trial_set == "training":
            drawn = self.task.training_trials(rng, self.curriculum)
        else:
            drawn = self.task.post_evaluation_trials()
        count = len(next(iter(drawn.values())))
        if trial is not None:
            if not 0 <= trial < count:
                raise FarsaError(f"options trial={trial}: the {self.trial_set} set has trials 0 to {count - 1}")
            numbers = np.full(self.n, trial)
        elif self.trial_set == "training":
            numbers = rng.integers(count, size=self.n)
        else:
            numbers = np.arange(self.n) % count
        self.trials = {key: np.asarray(values)[numbers] for key, values in drawn.items()}
        self.rollout.begin(self.sim, self.trials, 1)
        self.step_index, self.scored = 0, np.zeros(self.n)
        self.running, self.ended = None, np.zeros(self.n, dtype=bool)  # running: None, all
        return numbers

    def observe(self) -> np.ndarray:
        self.rollout.sense(self.sim, self.inputs)
        return self.inputs.reshape(self.n, -1).copy()

    def step(self, actions: np.ndarray):
        """(n, robots * n_out) commands -> observations, rewards, and which simulations have ended
        (the task's early end, or unstable)."""
        if self.trials is None:
            raise FarsaError("step before reset: call reset() first, which draws the episode's trial")
        commands = np.clip(np.asarray(actions, dtype=float).reshape(self.n * self.team.robots, self.n_out), 0.0, 1.0)
        self.rollout.act(self.sim, commands, self.step_index, self.running)
        running = self.task.still_running(self.sim, self.step_index)
        self.step_index += 1
        if running is not None:
            self.running = running
            self.ended[:] = True
            self.ended[running] = False
        self.ended |= self.sim.failed
        score, _ = self.rollout.score(self.sim, self.trials, self.curriculum)
        rewards, self.scored = score - self.scored, score
        return self.observe(), rewards, self.ended.copy()

    @property
    def at_length(self) -> bool:
        return self.step_index >= self.task.trial_steps


class FarsaEnv(gymnasium.Env):
    """One simulation of a farsa experiment, one trial an episode (see the module's docstring).

    experiment: a conf/experiment name (icub_reach, ...); overrides: Hydra override lines;
    trials: "training" (drawn as evolution draws them) or "post_evaluation"; any other keyword
    becomes an override, `__` standing for a dot (task__duration_s=2.0).
    reset(options={"trial": i}) runs trial i of the set drawn from the seed.
    """

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, experiment: str, overrides=(), trials: str = "training", render_mode=None, **settings):
        if render_mode not in (None, "rgb_array"):
            raise FarsaError(f"render_mode={render_mode!r}: farsa's envs render rgb_array frames (or none); "
                             "to watch a policy live, use python -m farsa.gui")
        self.episodes = _Episodes(experiment, 1, overrides, trials, settings)
        self.observation_space, self.action_space = self.episodes.observation_space, self.episodes.action_space
        self.render_mode, self._view = render_mode, None
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.experiment.control_dt}

    @property
    def experiment(self) -> Experiment:
        return self.episodes.experiment

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        trial = self.episodes.draw(self.np_random, (options or {}).get("trial"))
        return self.episodes.observe()[0], {"trial": int(trial[0])}

    def render(self):
        """The simulation now, as a (480, 640, 3) uint8 frame, the camera as a replay video's."""
        if self.render_mode is None:
            return None
        import mujoco

        from .analysis import video

        if self._view is None:  # the world made readable (a sky, a floor, shadows), as replay videos show it
            model = video.readable(self.experiment.xml)
            self._view = (model, mujoco.MjData(model), video.renderer(model, 640, 480), None)
        model, data, renderer, camera = self._view
        sim = self.episodes.sim
        data.qpos[:] = sim.qpos[0]
        if model.nmocap:
            data.mocap_pos[:] = sim.mocap_pos[0]
        mujoco.mj_forward(model, data)
        if camera is None:
            camera = video.camera_on(model, data.xpos)
            self._view = (model, data, renderer, camera)
        renderer.update_scene(data, camera, video.scene_options())
        return renderer.render()

    def close(self):
        if self._view is not None:
            self._view[2].close()
            self._view = None

    def step(self, action):
        observations, rewards, ended = self.episodes.step(np.asarray(action)[None])
        return observations[0], float(rewards[0]), bool(ended[0]), bool(self.episodes.at_length and not ended[0]), {}


class FarsaVectorEnv(VectorEnv):
    """num_envs simulations of a farsa experiment in one batch, stepped in one call (see the module's
    docstring); the same arguments as FarsaEnv. With trials="post_evaluation" simulation i runs trial
    i (modulo the set's size): num_envs=2304 post-evaluates a reach policy on every target at once."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, experiment: str, num_envs: int = 1, overrides=(), trials: str = "training", render_mode=None,
                 **settings):
        if render_mode is not None:
            raise FarsaError(f"render_mode={render_mode!r}: farsa's envs do not render")
        if num_envs < 1:
            raise FarsaError(f"num_envs={num_envs}: give at least 1")
        self.episodes = _Episodes(experiment, num_envs, overrides, trials, settings)
        self.num_envs = num_envs
        self.single_observation_space = self.episodes.observation_space
        self.single_action_space = self.episodes.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._ended = False

    @property
    def experiment(self) -> Experiment:
        return self.episodes.experiment

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self._ended = False
        trials = self.episodes.draw(self.np_random, (options or {}).get("trial"))
        return self.episodes.observe(), {"trial": trials}

    def step(self, actions):
        if self._ended:  # next-step autoreset: every simulation ended on the last step
            observations, infos = self.reset()
            none = np.zeros(self.num_envs, dtype=bool)
            return observations, np.zeros(self.num_envs), none, none.copy(), infos
        observations, rewards, ended = self.episodes.step(actions)
        self._ended = self.episodes.at_length or bool(ended.all())
        if not self._ended:  # an ended simulation idles (frozen, reward 0) until the batch ends
            none = np.zeros(self.num_envs, dtype=bool)
            return observations, rewards, none, none.copy(), {}
        return observations, rewards, ended, ~ended, {}


def register() -> list[str]:
    """farsa/<experiment>-v0 for every shipped experiment; the ids."""
    ids = []
    for name in groups().get("experiment", []):
        env_id = f"farsa/{name}-v0"
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point="farsa.gym:FarsaEnv", vector_entry_point="farsa.gym:FarsaVectorEnv",
                               kwargs={"experiment": name})
        ids.append(env_id)
    return ids


ENV_IDS = register()
