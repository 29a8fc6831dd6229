"""`python -m farsa.baselines.ppo`: Stable-Baselines3's PPO on a farsa experiment, post-evaluated as
evolution's runs are.

It trains on farsa.gym's vector form (one batch of simulations, stepped in one call), then runs
the deterministic policy as the controller of farsa's own post-evaluation (the task's full set,
its early ends included), so its figure reads against an evolutionary run's. It needs the `rl`
extra (pip install -e ".[rl]"), which brings torch and stays out of CI's install.

    python -m farsa.baselines.ppo icub_reach --steps 20000000 --seed 1 --out /var/tmp/ppo/seed1

Writes OUT/result.json (the budget, the wall time, the post-evaluation) and OUT/policy.npz (the
policy's weights, numpy arrays: no pickle).
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import time

# torch and numba's OpenMP pools spun against each other here: two PPO runs on 2 cores ran at
# 1 500 steps/s each, not the 22 000 each they run at with their idle threads asleep (December 2026)
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from ..errors import FarsaError  # noqa: E402
from ..progress import duration  # noqa: E402


def _imports():
    try:  # before farsa's engines load numba: triton's LLVM (torch._dynamo, which Adam loads) crashes after llvmlite's
        import torch
        import torch._dynamo  # noqa: F401
        from stable_baselines3 import PPO
        from stable_baselines3.common.callbacks import BaseCallback
        from stable_baselines3.common.vec_env import VecEnv, VecNormalize
    except ImportError as err:
        raise FarsaError(f"the PPO baseline needs the rl extra ({err.name} is missing): pip install -e \".[rl]\"") from None
    return torch, PPO, BaseCallback, VecEnv, VecNormalize


def batch_for_sb3(envs, VecEnv):
    """A FarsaVectorEnv as Stable-Baselines3's VecEnv: actions in [-1, 1] (PPO's Gaussian likes them
    centred), each episode's last observation in its info, the batch reset when its episodes end
    (they end together)."""
    import gymnasium

    class FarsaBatch(VecEnv):
        def __init__(self):
            space = envs.single_action_space
            super().__init__(envs.num_envs, envs.single_observation_space,
                             gymnasium.spaces.Box(-1.0, 1.0, space.shape, np.float32))
            self.seed_next, self.actions = None, None

        def reset(self):
            observations, _ = envs.reset(seed=self.seed_next)
            self.seed_next = None
            return observations.astype(np.float32)

        def step_async(self, actions):
            self.actions = (np.clip(actions, -1.0, 1.0) + 1.0) / 2.0

        def step_wait(self):
            observations, rewards, terminated, truncated, _ = envs.step(self.actions)
            dones = terminated | truncated
            infos = [{} for _ in range(self.num_envs)]
            if dones.any():  # they end together (farsa.gym), so the whole batch starts again
                for i in np.flatnonzero(dones):
                    infos[i] = {"terminal_observation": observations[i].astype(np.float32),
                                "TimeLimit.truncated": bool(truncated[i])}
                observations, _ = envs.reset()
            return observations.astype(np.float32), rewards.astype(np.float32), dones, infos

        def seed(self, seed=None):
            self.seed_next = seed
            return [seed] * self.num_envs

        def close(self):
            pass

        def get_attr(self, name, indices=None):
            return [getattr(envs, name)] * len(self._get_indices(indices))

        def set_attr(self, name, value, indices=None):
            raise FarsaError(f"set_attr({name!r}): the farsa batch has no per-env attributes")

        def env_method(self, name, *args, indices=None, **kwargs):
            raise FarsaError(f"env_method({name!r}): the farsa batch has no per-env methods")

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * len(self._get_indices(indices))

    return FarsaBatch()


def train(experiment: str, steps: int, seed: int, out: pathlib.Path, num_envs: int, overrides: list[str],
          policy_layers: tuple[int, ...] = (64, 64)) -> dict:
    """PPO for `steps` simulation steps, its policy an MLP of `policy_layers` (tanh; the value
    function keeps SB3's 64, 64), then farsa's post-evaluation of it: result.json's contents."""
    torch, PPO, BaseCallback, VecEnv, VecNormalize = _imports()
    from ..gym import FarsaVectorEnv

    torch.set_num_threads(1)
    envs = FarsaVectorEnv(experiment, num_envs=num_envs, overrides=overrides)
    trial_steps = envs.experiment.task.trial_steps
    batch = VecNormalize(batch_for_sb3(envs, VecEnv), norm_obs=False, norm_reward=True)
    batch.seed(seed)
    model = PPO("MlpPolicy", batch, n_steps=trial_steps, batch_size=_batch_size(trial_steps * num_envs), seed=seed,
                device="cpu", verbose=0, policy_kwargs={"net_arch": {"pi": list(policy_layers), "vf": [64, 64]}})
    started = time.perf_counter()

    class Progress(BaseCallback):
        def _on_rollout_end(self):
            done, elapsed = self.num_timesteps, time.perf_counter() - started
            print(f"ppo {experiment} seed {seed}: {done}/{steps} steps, {done / elapsed:.0f} steps/s, "
                  f"elapsed {duration(elapsed)}, ETA {duration(elapsed * (steps - done) / max(done, 1))}", flush=True)

        def _on_step(self):
            return True

    model.learn(total_timesteps=steps, callback=Progress())
    wall = time.perf_counter() - started
    report = post_evaluate(envs.experiment, model)
    out.mkdir(parents=True, exist_ok=True)
    np.savez(out / "policy.npz", **{k: v.detach().cpu().numpy() for k, v in model.policy.state_dict().items()})
    result = {"experiment": experiment, "overrides": overrides, "algorithm": "ppo (stable-baselines3, defaults but n_steps "
              f"{trial_steps} and batch {model.batch_size}, rewards normalised)", "seed": seed, "num_envs": num_envs,
              "policy_layers": list(policy_layers),
              "policy_parameters": int(sum(p.numel() for p in model.policy.mlp_extractor.policy_net.parameters())
                                       + sum(p.numel() for p in model.policy.action_net.parameters())),
              "simulation_steps": int(model.num_timesteps), "wall_s": round(wall, 1),
              "post_evaluation": {k: v for k, v in report.items() if not isinstance(v, list)}}
    (out / "result.json").write_text(json.dumps(result, indent=2) + "\n")
    return result


def _batch_size(rollout: int) -> int:
    """The largest divisor of the rollout up to 4096: mini-batches of one size."""
    return max(d for d in range(1, min(4096, rollout) + 1) if rollout % d == 0)


def post_evaluate(experiment, model) -> dict:
    """The deterministic policy as the controller of farsa's post-evaluation: the task's report."""
    trials = experiment.task.post_evaluation_trials()

    def controller(step, sensed, sim):
        actions, _ = model.predict(sensed.reshape(sim.nsim, -1).astype(np.float32), deterministic=True)
        return ((np.clip(actions, -1.0, 1.0) + 1.0) / 2.0).reshape(len(sensed), -1)

    _, _, details = experiment.evaluate(None, trials, controller=controller)
    return experiment.task.report({k: v[0] for k, v in details.items()})


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m farsa.baselines.ppo", description=__doc__.splitlines()[0])
    parser.add_argument("experiment", help="a conf/experiment name, e.g. icub_reach")
    parser.add_argument("--steps", type=int, default=1_000_000, help="simulation steps to train on (default 1e6)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--num-envs", type=int, default=64, help="simulations in the batch (default 64)")
    parser.add_argument("--out", type=pathlib.Path, required=True, help="where result.json and policy.npz go")
    parser.add_argument("--policy-layers", default="64,64",
                        help="the policy's hidden layers (default SB3's 64,64; 4: the reach network's size, 46 weights)")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides, e.g. engine=dynamic")
    args = parser.parse_intermixed_args(argv)  # the overrides may follow the options
    try:
        layers = tuple(int(size) for size in args.policy_layers.split(","))
    except ValueError:
        raise SystemExit(f"error: --policy-layers {args.policy_layers}: give layer sizes, e.g. 64,64 or 4") from None
    try:
        result = train(args.experiment, args.steps, args.seed, args.out, args.num_envs, args.overrides, layers)
    except FarsaError as err:
        raise SystemExit(f"error: {err}") from None
    print(json.dumps(result["post_evaluation"]))


if __name__ == "__main__":
    main()
