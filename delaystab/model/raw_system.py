"""A linear delay system given directly by its matrices (a file's ``system`` section).

x'(t) = A x(t) + sum_k B_k x(t - tau_k): the form of the literature's benchmark systems.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .delay import Delay


@dataclass(frozen=True)
class RawSystem:
    """A raw linear DDE with exact (sympy) matrices; validated by `delaystab.spec.network_file`.

    Attributes
    ----------
    name: a title.
    A: the N x N undelayed matrix.
    delays: the delayed terms as (B_k, delay_k) pairs, in the file's order.
    file: the file it came from.
    keys: where each term is in the file (for messages), ``system.delays[k]``.
    """

    name: str
    A: sp.ImmutableMatrix
    delays: tuple[tuple[sp.ImmutableMatrix, Delay], ...]
    file: str | None = None
    warnings: tuple[str, ...] = ()
    uncertainty: object = None   # the box of the file's uncertain values (model.uncertainty)

    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    def state_labels(self) -> tuple[str, ...]:
        return tuple(f"x{k + 1}" for k in range(self.n_states))

    @property
    def free_symbols(self) -> set:
        out = set(self.A.free_symbols)
        for B, delay in self.delays:
            out |= B.free_symbols | delay.free_symbols
        return out
