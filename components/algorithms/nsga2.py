"""NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002): Pareto-front evolution over the
objectives a task declares (`Task.objectives`: the grasp's D, T, O, C, Q and G, a reach's
mean fitness and worst distance), with pymoo's operators.

Each generation `population` children are bred from the parents by binary tournaments
(lower front rank wins, then larger crowding distance, then the first drawn), pymoo's
simulated binary crossover and polynomial mutation; parents and children together are cut
back to `population` by pymoo's non-dominated sorting and crowding distance
(`RankAndCrowding`). Parents keep the objectives they were measured with. On one
objective (no task objectives given) it is a (mu + lambda) GA with crowding.

State: `parents` (real genes) with their `objectives` (maximised), `rank` and `crowding`;
the asked `children` between ask and tell; `objective_names`; `told`; the PCG64 state
`rng`; `best_params`, `best_fitness` (the generation's best child by the task's fitness).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.errors import FarsaError, require
from farsa.interfaces import Algorithm, AlgorithmConfig, MultiObjective
from farsa.registry import register

from ._bit_genome import generator
from farsa.ranges import ranged


@dataclasses.dataclass
class Nsga2Config(AlgorithmConfig):
    name: str = "nsga2"
    generations: int = ranged(1000, ge=1, le=10**8)
    population: int = ranged(40, ge=2, le=100000)  # parents, and children per generation
    crossover_rate: float = ranged(0.9, ge=0, le=1)  # per mating (pymoo's SBX prob)
    crossover_eta: float = ranged(15.0, gt=0, le=1e4)  # SBX distribution index: larger keeps children nearer their parents
    mutation_eta: float = ranged(20.0, gt=0, le=1e4)  # polynomial mutation's index; each gene mutates with probability 1/n


def _pymoo():
    from pymoo.core.population import Population
    from pymoo.core.problem import Problem
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.operators.survival.rank_and_crowding import RankAndCrowding

    return Population, Problem, SBX, PM, RankAndCrowding


@register("algorithm", "nsga2")
class Nsga2(Algorithm, MultiObjective):
    Config = Nsga2Config

    @staticmethod
    def validate(cfg) -> None:
        Algorithm.validate(cfg)
        require(cfg.population >= 4 and cfg.population % 2 == 0, "algorithm.population", "an even number, at least 4",
                cfg.population)

    def init(self, seed: np.random.SeedSequence) -> dict:
        rng = np.random.default_rng(seed)
        bound = self.cfg.weight_range
        return {"parents": np.empty((0, self.num_parameters)), "objectives": np.empty((0, 0)),
                "rank": np.empty(0, dtype=np.int64), "crowding": np.empty(0), "objective_names": [],
                "children": rng.uniform(-bound, bound, (self.cfg.population, self.num_parameters)),
                "told": 0, "rng": rng.bit_generator.state, "best_params": None, "best_fitness": -np.inf}

    def _problem(self, objectives: int):
        _, Problem, *_ = _pymoo()
        return Problem(n_var=self.num_parameters, n_obj=objectives, xl=-self.cfg.weight_range, xu=self.cfg.weight_range)

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        if not len(state["parents"]):  # the first generation: the random population drawn at init
            return state["children"], state
        Population, _, SBX, PM, _ = _pymoo()
        rng = generator(state["rng"])
        n = self.cfg.population
        drawn = rng.integers(0, n, size=(n, 2))  # n binary tournaments: n/2 matings of two winners
        a, b = drawn[:, 0], drawn[:, 1]
        rank, crowding = state["rank"], state["crowding"]
        b_wins = (rank[b] < rank[a]) | ((rank[b] == rank[a]) & (crowding[b] > crowding[a]))
        winners = np.where(b_wins, b, a).reshape(-1, 2)
        problem = self._problem(state["objectives"].shape[1])
        parents = Population.new(X=state["parents"])
        children = SBX(prob=self.cfg.crossover_rate, eta=self.cfg.crossover_eta).do(problem, parents, parents=winners,
                                                                                   random_state=rng)
        children = PM(eta=self.cfg.mutation_eta).do(problem, children, random_state=rng)
        x = np.clip(children.get("X"), -self.cfg.weight_range, self.cfg.weight_range)
        return x, state | {"children": x, "rng": rng.bit_generator.state}

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        return self.tell_objectives(state, fitness, {"fitness": np.asarray(fitness, dtype=np.float64)})

    def tell_objectives(self, state: dict, fitness: np.ndarray, objectives: dict) -> dict:
        fitness = np.asarray(fitness, dtype=np.float64)
        names = list(objectives)
        if state["objective_names"] and names != list(state["objective_names"]):
            raise FarsaError(f"nsga2: this generation's objectives {names} differ from the run's {state['objective_names']}")
        scores = np.stack([np.asarray(objectives[k], dtype=np.float64) for k in names], axis=1)
        Population, _, _, _, RankAndCrowding = _pymoo()
        rng = generator(state["rng"])
        pool_x = np.concatenate([state["parents"], state["children"]]) if len(state["parents"]) else state["children"]
        pool_f = np.concatenate([state["objectives"], scores]) if len(state["parents"]) else scores
        pool = Population.new(X=pool_x, F=-pool_f, index=np.arange(len(pool_x)))  # pymoo minimises
        kept = RankAndCrowding().do(self._problem(len(names)), pool, n_survive=self.cfg.population, random_state=rng)
        best = int(np.argmax(fitness))
        return state | {"parents": pool_x[kept.get("index")], "objectives": pool_f[kept.get("index")],
                        "rank": kept.get("rank").astype(np.int64), "crowding": kept.get("crowding").astype(np.float64),
                        "objective_names": names, "told": int(state["told"]) + 1, "rng": rng.bit_generator.state,
                        "best_params": state["children"][best], "best_fitness": float(fitness[best])}

    def front(self, state: dict) -> dict | None:
        """The parents' first front: each member's objectives, for the run log's /farsa/front."""
        if not len(state["parents"]):
            return None
        first = state["rank"] == 0
        return {"objectives": list(state["objective_names"]), "front": np.round(state["objectives"][first], 6).tolist()}

    def logged(self, state: dict) -> dict:
        return {"front_size": int((state["rank"] == 0).sum())}

    def candidates(self, state: dict) -> np.ndarray:
        """The first front: every trade-off the run kept."""
        return state["parents"][state["rank"] == 0]

    def describe(self) -> dict:
        return super().describe() | {"population": self.cfg.population, "crossover": f"SBX eta {self.cfg.crossover_eta}, "
                                     f"rate {self.cfg.crossover_rate}", "mutation": f"polynomial, eta {self.cfg.mutation_eta}",
                                     "genes": f"real, in [-{self.cfg.weight_range}, {self.cfg.weight_range}]"}
