"""farsa.gym: every shipped experiment passes Gymnasium's checker, and an episode is farsa's trial."""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import farsa
import farsa.gym
from farsa.errors import FarsaError


def _episode(env, seed, policy, options=None):
    observation, info = env.reset(seed=seed, options=options)
    observations, rewards = [observation], []
    while True:
        observation, reward, terminated, truncated, _ = env.step(policy(observation))
        observations.append(observation)
        rewards.append(reward)
        if terminated or truncated:
            return info, np.array(observations), np.array(rewards), terminated


@pytest.mark.parametrize("env_id", farsa.gym.ENV_IDS)
def test_every_experiment_passes_gymnasiums_checker(env_id):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        env = gymnasium.make(env_id)
        check_env(env.unwrapped, skip_render_check=True)
    gym_warnings = [str(w.message) for w in caught if "gymnasium" in w.filename]
    assert gym_warnings == []
    inner = env.unwrapped
    assert inner.observation_space.shape == (inner.experiment.team.robots * inner.experiment.network.n_in,)
    assert inner.action_space.shape == (inner.experiment.team.robots * inner.experiment.network.n_out,)
    info, observations, rewards, terminated = _episode(env, 3, lambda o: env.action_space.sample())
    assert terminated or len(rewards) == inner.experiment.task.trial_steps  # the trial's length, truncated
    assert all(inner.observation_space.contains(o) for o in observations) and np.isfinite(rewards).all()


@pytest.mark.parametrize("name", ["icub_reach", "icub_reach_grasp", "marxbot_aggregation"])
def test_an_episode_driven_by_a_genome_is_farsas_trial(name):
    """The network's own commands, through the env: the episode's rewards add up to the fitness farsa
    gives that genome on the same trial, drawn from the same seed."""
    env = farsa.gym.FarsaEnv(name)
    reference = farsa.compile(farsa.compose([f"+experiment={name}"]))
    genome = np.random.default_rng(11).uniform(-2, 2, (1, reference.num_parameters))
    network, team = reference.network, reference.team
    network.load_team(genome, team, 1)

    def policy(observation):
        return network.step_team(observation.reshape(team.robots, -1)).reshape(-1)

    info, _, rewards, _ = _episode(env, 5, policy)
    trials = reference.training_trials(np.random.default_rng(5))
    _, per_trial, _ = reference.evaluate(genome, trials)
    assert rewards.sum() == pytest.approx(per_trial[0, info["trial"]], abs=1e-9)
    assert np.count_nonzero(rewards) > len(rewards) // 10 or name != "icub_reach"  # the reach's reward is dense


def test_an_early_end_is_terminated_alone_and_idles_in_the_batch():
    """The reach's arm held still settles: the single env ends there, terminated, with farsa's
    fitness for the trial; in a batch it idles, reward 0, and is terminated when the batch ends."""
    still = np.full(6, 0.5)  # joint velocities: 0.5 commands none
    env = farsa.gym.FarsaEnv("icub_reach")
    info, _, rewards, terminated = _episode(env, 2, lambda o: still)
    reference = farsa.compile(farsa.compose(["+experiment=icub_reach"]))
    _, per_trial, _ = reference.evaluate(None, reference.training_trials(np.random.default_rng(2)),
                                         controller=lambda step, sensed, sim: np.tile(still, (len(sensed), 1)))
    assert terminated and len(rewards) < 20 and rewards.sum() == pytest.approx(per_trial[0, info["trial"]], abs=1e-12)
    envs = farsa.gym.FarsaVectorEnv("icub_reach", num_envs=4, task__duration_s=2.0)
    envs.reset(seed=2)
    moving = np.random.default_rng(3).uniform(0, 1, (50, 4, 6))
    moving[:, :2] = 0.5  # simulations 0 and 1 held still
    for k in range(50):
        _, rewards, terminated, truncated, _ = envs.step(moving[k])
        if k > 20:
            assert (rewards[:2] == 0).all()
    np.testing.assert_array_equal(terminated, [True, True, False, False])
    np.testing.assert_array_equal(truncated, [False, False, True, True])


def test_the_same_seed_gives_the_same_episode():
    env = farsa.gym.FarsaEnv("icub_reach_grasp")
    actions = np.random.default_rng(0).uniform(0, 1, (env.experiment.task.trial_steps, env.action_space.shape[0]))
    runs = []
    for _ in range(2):
        step = iter(actions)
        runs.append(_episode(env, 9, lambda o: next(step)))
    assert runs[0][0] == runs[1][0]
    np.testing.assert_array_equal(runs[0][1], runs[1][1])
    np.testing.assert_array_equal(runs[0][2], runs[1][2])
    other = _episode(env, 9, lambda o: actions[0], options={"trial": (runs[0][0]["trial"] + 1) % 4})
    assert other[0]["trial"] != runs[0][0]["trial"]


def test_a_vector_env_steps_a_thousand_simulations_in_one_batch():
    envs = gymnasium.make_vec("farsa/icub_reach-v0", num_envs=1000)
    inner = envs.unwrapped if hasattr(envs, "unwrapped") else envs
    observations, info = envs.reset(seed=4)
    assert observations.shape == (1000, 3) and len(np.unique(info["trial"])) > 300
    steps = inner.experiment.task.trial_steps
    actions = np.random.default_rng(1).uniform(0, 1, (steps, 1000, 6))
    total = np.zeros(1000)
    for k in range(steps):
        observations, rewards, terminated, truncated, _ = envs.step(actions[k])
        total += rewards
        assert not terminated.any() and truncated.all() == (k == steps - 1)
    # next-step autoreset: a fresh batch of trials, nothing scored
    observations, rewards, terminated, truncated, info = envs.step(actions[0])
    assert (rewards == 0).all() and not (terminated | truncated).any() and "trial" in info
    # simulation 7 of the batch is the single env on its trial, under the same commands
    single = farsa.gym.FarsaEnv("icub_reach")
    step = iter(actions[:, 7])
    _, _, rewards_alone, _ = _episode(single, 4, lambda o: next(step), options={"trial": int(inner_trials(envs, 4)[7])})
    assert rewards_alone.sum() == pytest.approx(total[7], abs=1e-12)


def inner_trials(envs, seed):
    """The trial numbers a reset with this seed draws (the same draw again)."""
    _, info = envs.reset(seed=seed)
    return info["trial"]


def test_post_evaluation_runs_every_target_in_turn():
    envs = farsa.gym.FarsaVectorEnv("icub_reach", num_envs=2304, trials="post_evaluation")
    _, info = envs.reset(seed=0)
    np.testing.assert_array_equal(info["trial"], np.arange(2304))


@pytest.mark.parametrize("kwargs, culprit", [
    ({"experiment": "icub_reech"}, "icub_reech"),
    ({"experiment": "icub_reach", "trials": "test"}, "trials='test'"),
    ({"experiment": "icub_reach", "task__duration": 2.0}, "duration"),
    ({"experiment": "icub_reach", "render_mode": "human"}, "render_mode"),
])
def test_bad_arguments_get_one_line_naming_them(kwargs, culprit):
    with pytest.raises(FarsaError) as err:
        farsa.gym.FarsaEnv(**kwargs)
    assert culprit in str(err.value) and "\n" not in str(err.value)


def test_a_trial_outside_the_set_is_refused():
    env = farsa.gym.FarsaEnv("khepera_phototaxis")
    with pytest.raises(FarsaError, match="step before reset"):
        env.step(env.action_space.sample())
    with pytest.raises(FarsaError, match="options trial=99"):
        env.reset(seed=0, options={"trial": 99})


RENDER_CHECK = """
import numpy as np, gymnasium, farsa.gym
from gymnasium.utils.env_checker import check_env
env = gymnasium.make("farsa/icub_reach_grasp-v0", render_mode="rgb_array")
check_env(env.unwrapped)  # its render check too
env.reset(seed=0)
first = env.render()
for _ in range(40):
    env.step(np.ones(env.action_space.shape))  # every motor to its end: the arm moves
later = env.render()
env.close()
assert first.shape == (480, 640, 3) and first.dtype == np.uint8 and first.std() > 10
print("moved", np.abs(first.astype(int) - later).mean())
"""


def test_rgb_array_frames_show_the_simulation_moving():
    # a process of its own: MuJoCo picks its GL backend once, when first imported, and this one
    # may have imported it before farsa chose EGL for the missing display
    done = subprocess.run([sys.executable, "-c", RENDER_CHECK], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert float(done.stdout.split()[-1]) > 1  # the arm moved in the picture
