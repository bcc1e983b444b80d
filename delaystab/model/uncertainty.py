"""The uncertainty of a network file: a box of parameters, each in a closed interval.

A network (or raw system) file may give, instead of one value, an interval for

- a link's delay, ``tau: [0.05, 0.3]`` (constant but unknown, each link independently) [s],
  or ``tau: {range: [0.05, 0.3], rate: 0.5}`` (time-varying, tau(t) in the range with
  |tau'(t)| <= 0.5, dimensionless; ``rate: unbounded``: any rate);
- a scalar coupling weight or pinning gain, ``weight: {nominal: 2.0, range: [1.8, 2.2]}``,
  or a matrix one's entries, each (i, j) = (j, i) entry its own parameter;
- an agent's relative measurement gain error, ``uncertainty: {measurement: {R1: [-0.2,
  0.2]}}``: the agent's positions are read as (1 + delta) q (dimensionless);
- a raw system's matrix entry, ``{nominal: 0.5, range: [0.2, 0.8]}``.

The analyses that ignore the uncertainty use the nominal value (a delay interval's upper
end, as for a time-varying delay's bound). `Uncertainty` is the box: one `Parameter` per
non-degenerate interval (an interval of one point is no uncertainty). Its vertices are the
2^m corners, m the number of uncertain parameters.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import sympy as sp

#: the kinds of uncertain parameter, as the file names them
KINDS = ("delay", "weight", "pinning", "measurement", "entry")
#: the rate of a time-varying delay with no bound on its derivative
UNBOUNDED = "unbounded"


@dataclass(frozen=True)
class Parameter:
    """One uncertain parameter.

    name: its symbol's name in the uncertain error DDE (``tau_R1_R2``, ``w_R1_R2``,
        ``delta_R1``, ``k_R1``, ``a_1_2``), unique in the file.
    kind: one of `KINDS`.
    key: where the file gives it (dotted path, ``coupling.edges[0].tau``).
    label: as printed (``tau R1-R2``, ``weight R1-R2``, ``measurement R1``).
    nominal, lo, hi: exact rationals, lo <= nominal <= hi, lo < hi.
    line: its line in the file (None when unknown).
    rate: a delay's rate bound: None (constant but unknown), a rational mu >= 0
        (time-varying, |tau'(t)| <= mu) or `UNBOUNDED` (time-varying at any rate).
    """

    name: str
    kind: str
    key: str
    label: str
    nominal: sp.Rational
    lo: sp.Rational
    hi: sp.Rational
    line: int | None = None
    rate: object = None

    @property
    def varying(self) -> bool:
        """A time-varying delay (a rate stated)."""
        return self.rate is not None

    def rate_text(self) -> str:
        """``|tau R1-R2'(t)| <= 0.5``, ``any rate``, or ``constant``."""
        from .delay import format_value
        if self.rate is None:
            return "constant"
        if self.rate == UNBOUNDED:
            return "time-varying at any rate"
        return f"time-varying, |{self.label}'(t)| <= {format_value(self.rate)}"

    @property
    def symbol(self) -> sp.Symbol:
        """The real symbol that stands for it in the uncertain error DDE."""
        return sp.Symbol(self.name, real=True)

    def interval_text(self) -> str:
        from .delay import format_value
        return f"[{format_value(self.lo)}, {format_value(self.hi)}]"


@dataclass(frozen=True)
class Uncertainty:
    """The box of a file's uncertain parameters (`Parameter`, in the file's order)."""

    parameters: tuple[Parameter, ...] = ()

    def __bool__(self) -> bool:
        return bool(self.parameters)

    def __len__(self) -> int:
        return len(self.parameters)

    @property
    def delays(self) -> tuple[Parameter, ...]:
        return tuple(p for p in self.parameters if p.kind == "delay")

    @property
    def matrix_parameters(self) -> tuple[Parameter, ...]:
        """The parameters A and B_k depend on (every kind but the delays)."""
        return tuple(p for p in self.parameters if p.kind != "delay")

    def by_name(self, name: str) -> Parameter:
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(name)

    def nominal(self) -> dict[str, sp.Rational]:
        return {p.name: p.nominal for p in self.parameters}

    def vertices(self, parameters=None):
        """The corners of the box of ``parameters`` (default: all) as dicts name -> value,
        in lexicographic order (lo before hi), 2^m of them; a generator."""
        params = self.parameters if parameters is None else tuple(parameters)
        for corner in itertools.product(*[(p.lo, p.hi) for p in params]):
            yield {p.name: v for p, v in zip(params, corner)}

    def statement(self) -> str:
        """``tau R1-R2 in [0, 0.3], measurement R1 in [-0.2, 0.2]``."""
        return ", ".join(f"{p.label} in {p.interval_text()}" + (
            f" ({p.rate_text()})" if p.varying else "") for p in self.parameters)
