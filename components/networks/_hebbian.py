"""Hebbian plasticity of the layered network's connections during a trial, by rules whose
coefficients are evolved (one set per plastic layer):

- `hebb`: dw = eta * pre * post
- `oja`: dw = eta * post * (pre - post * w) (Oja 1982: the weights stay bounded)
- `abcd`: dw = eta * (A pre post + B pre + C post + D), the evolved rule of Floreano &
  Urzelai (2000), here with real coefficients per layer rather than a rule per synapse.

A learning rate decodes from a parameter p in [-5, 5] as |p| / 5 * max_learning_rate, A-D
as p / 5 in [-1, 1]. Weights start each trial at the genome's values and stay in
[-weight_bound, weight_bound].
"""

from __future__ import annotations

import numpy as np

PARAMETER_RANGE = 5.0
RULES = ("hebb", "oja", "abcd")


def coefficient_blocks(rule: str, layers: list[str]) -> list[tuple[str, tuple]]:
    """The genome blocks of a rule's coefficients, per plastic layer."""
    blocks = []
    for layer in layers:
        blocks.append((f"eta_{layer}", (1,)))
        if rule == "abcd":
            blocks.append((f"abcd_{layer}", (4,)))
    return blocks


def per_row(weights: np.ndarray, copies: int) -> np.ndarray:
    """(P, i, j) genome weights -> (P, T, i, j): each row's own copy, to change during its trial."""
    return np.repeat(weights[:, None], copies, axis=1)


def forward(x: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """(P, T, i) through each row's own (P, T, i, j) weights."""
    return np.einsum("pti,ptij->ptj", x, weights)


def update(weights, pre, post, eta, abcd, rule: str, bound: float) -> None:
    """One step of the rule, in place. eta (P,), abcd (P, 4) or None."""
    pre_, post_ = pre[..., :, None], post[..., None, :]
    if rule == "hebb":
        change = pre_ * post_
    elif rule == "oja":
        change = post_ * (pre_ - post_ * weights)
    else:
        a, b, c, d = (abcd[:, k, None, None, None] for k in range(4))
        change = a * pre_ * post_ + b * pre_ + c * post_ + d
    weights += eta[:, None, None, None] * change
    np.clip(weights, -bound, bound, out=weights)


def learning_rate(params: np.ndarray, max_rate: float) -> np.ndarray:
    return np.minimum(np.abs(params[:, 0]) / PARAMETER_RANGE, 1.0) * max_rate


def abcd_coefficients(params: np.ndarray) -> np.ndarray:
    return np.clip(params / PARAMETER_RANGE, -1.0, 1.0)
