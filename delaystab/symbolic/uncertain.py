"""The uncertain error DDE: A(theta), B_k(theta) as exact functions of the file's uncertain
parameters theta (`delaystab.model.uncertainty`), and how each parameter enters them.

The derivation is `delaystab.symbolic.error_dde.derive`'s (seed eqs. 7, 8, 24-28) with each
uncertain value replaced by its symbol: a weight interval by w I_n, a pinning interval by
k I_n, a matrix weight's or pinning gain's uncertain entry by its symbol at (i, j) and
(j, i) (one parameter: the weight stays symmetric), a raw entry by its symbol, and each uncertain link delay by its own delay tau_e (one
delayed term B_e per uncertain link: the links' delays are independent). A measurement gain
error delta_i makes agent i's positions read as (1 + delta_i) q_i wherever the
synchronisation error zeta2 uses them (seed eq. 8 with measured positions; the reference
q_d is not measured), so that for the cross-coupled scheme

    zeta1_i' = -sum_j Lambda_ij [(1 + delta_i) q_i(t) - (1 + delta_j) q_j(t - tau_ij)]
               - K_i [(1 + delta_i) q_i(t) - q_d(t)].

How a parameter enters (`Dependence`) is decided symbolically: theta_i enters affinely when
every second derivative d^2 M / d theta_i^2 of every entry of A and every B_k is zero, and
the whole dependence is affine when every mixed second derivative is zero too. Products of
different parameters (w_ij (1 + delta_i)) make it multi-affine: affine in each parameter
when the others are fixed, which is what the vertex argument of a robust certificate needs
(`delaystab.lmi.robust`); a parameter that enters non-affinely is refused there.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property
from itertools import combinations

import numpy as np
import sympy as sp

from ..errors import SpecError
from ..model.dde import DelayTerm, LinearDDE
from ..model.delay import Delay
from ..model.network import Network
from ..model.raw_system import RawSystem
from ..model.uncertainty import Uncertainty
from . import error_dde


@dataclass(frozen=True)
class Dependence:
    """How the uncertain parameters enter A and the B_k.

    affine: name -> whether that parameter enters affinely (every d^2/d theta^2 zero).
    products: the pairs of parameters whose mixed second derivative is nonzero (they
        multiply each other somewhere).
    """

    affine: dict
    products: tuple[tuple[str, str], ...]

    @property
    def multi_affine(self) -> bool:
        """Affine in each parameter when the others are fixed."""
        return all(self.affine.values())

    @property
    def jointly_affine(self) -> bool:
        return self.multi_affine and not self.products

    def describe(self) -> str:
        if self.jointly_affine:
            return "affine: A and every B_k are affine in the parameters jointly"
        if self.multi_affine:
            pairs = ", ".join(f"{a}*{b}" for a, b in self.products)
            return ("multi-affine: affine in each parameter when the others are fixed "
                    f"(products {pairs})")
        bad = ", ".join(n for n, ok in self.affine.items() if not ok)
        return f"not affine in {bad}"

    def to_json(self) -> dict:
        return {"affine": dict(self.affine), "products": [list(p) for p in self.products],
                "multi_affine": self.multi_affine, "jointly_affine": self.jointly_affine}


@dataclass(frozen=True, eq=False)
class UncertainDDE:
    """zeta' = A(theta) zeta + sum_k B_k(theta) zeta(t - tau_k) + d(t), theta in a box.

    symbolic: the `ErrorDDE` derived with the parameters as symbols (an uncertain link's
        delay is its symbol tau_e).
    uncertainty: the box (`Uncertainty`).
    """

    symbolic: error_dde.ErrorDDE
    uncertainty: Uncertainty

    @property
    def name(self) -> str:
        return self.symbolic.name

    @property
    def n_states(self) -> int:
        return self.symbolic.n_states

    @cached_property
    def matrices(self) -> tuple[sp.ImmutableMatrix, ...]:
        """(A, B_1, ..., B_K), sympy, in the parameters' symbols."""
        return (self.symbolic.A,) + tuple(t.B for t in self.symbolic.terms)

    @cached_property
    def delay_names(self) -> tuple[str | None, ...]:
        """Per delayed term, the uncertain delay's name, or None for a known delay."""
        out = []
        for t in self.symbolic.terms:
            free = t.delay.free_symbols
            out.append(next(iter(free)).name if len(free) == 1 and t.delay.max.is_Symbol
                       else None)
        return tuple(out)

    @cached_property
    def delay_bounds(self) -> tuple[tuple[sp.Rational, sp.Rational], ...]:
        """Per delayed term, its interval [lo, hi] [s] (a known delay: [tau, tau])."""
        out = []
        for t, name in zip(self.symbolic.terms, self.delay_names):
            if name is None:
                out.append((sp.Rational(t.delay.max), sp.Rational(t.delay.max)))
            else:
                p = self.uncertainty.by_name(name)
                out.append((p.lo, p.hi))
        return tuple(out)

    @cached_property
    def dependence(self) -> Dependence:
        """How each matrix parameter enters A and the B_k (decided exactly)."""
        symbols = [p.symbol for p in self.uncertainty.matrix_parameters]
        affine = {s.name: all(sp.expand(sp.diff(v, s, 2)) == 0
                              for M in self.matrices for v in M if v.has(s))
                  for s in symbols}
        products = tuple((a.name, b.name) for a, b in combinations(symbols, 2)
                         if any(sp.expand(sp.diff(v, a, b)) != 0
                                for M in self.matrices for v in M if v.has(a) and v.has(b)))
        return Dependence(affine, products)

    def entering(self) -> list[tuple[str, str, str]]:
        """Per matrix parameter: (label, interval, where it enters: which of A, B_k)."""
        names = ["A"] + [f"B_{k + 1}" for k in range(len(self.symbolic.terms))]
        out = []
        for p in self.uncertainty.matrix_parameters:
            where = [n for n, M in zip(names, self.matrices) if M.has(p.symbol)]
            how = "affinely" if self.dependence.affine[p.name] else "NOT affinely"
            out.append((p.label, p.interval_text(), f"{how} in " + ", ".join(where)))
        return out

    @cached_property
    def _functions(self):
        symbols = [p.symbol for p in self.uncertainty.matrix_parameters]
        return [sp.lambdify(symbols, sp.Matrix(M), "numpy") for M in self.matrices]

    def at(self, point: dict | None = None) -> LinearDDE:
        """The numeric system at ``point`` (name -> value; missing names: nominal), its
        delays the point's (an uncertain delay's value) or the known ones."""
        values = {**{k: float(v) for k, v in self.uncertainty.nominal().items()},
                  **{k: float(v) for k, v in (point or {}).items()}}
        args = [values[p.name] for p in self.uncertainty.matrix_parameters]
        mats = [np.array(f(*args), dtype=float).reshape(self.n_states, self.n_states)
                for f in self._functions]
        taus = [values[name] if name is not None else float(lo)
                for name, (lo, _) in zip(self.delay_names, self.delay_bounds)]
        return LinearDDE(A=mats[0], terms=tuple(DelayTerm(B, Delay(tau))
                                                for B, tau in zip(mats[1:], taus)),
                         state_labels=self.symbolic.state_labels, name=self.name)

    def exact_at(self, point: dict) -> tuple[sp.ImmutableMatrix, ...]:
        """(A, B_1, ..., B_K) at ``point`` (name -> rational), exactly."""
        subs = {p.symbol: sp.Rational(point.get(p.name, p.nominal))
                for p in self.uncertainty.matrix_parameters}
        return tuple(sp.ImmutableMatrix(M.subs(subs)) for M in self.matrices)

    def to_text(self) -> str:
        """The derive section: the parameters, where each enters and how."""
        lines = ["Uncertain error DDE (each uncertain value as its symbol):"]
        for p in self.uncertainty.delays:
            lines.append(f"  {p.name}: {p.label} in {p.interval_text()} s, {p.rate_text()}, "
                         "its own delayed term")
        for label, interval, how in self.entering():
            lines.append(f"  {label} in {interval}: enters {how}")
        lines.append("  dependence: " + self.dependence.describe())
        names = ["A"] + [f"B_{k + 1}" for k in range(len(self.symbolic.terms))]
        for name, M, t in zip(names, self.matrices, (None,) + self.symbolic.terms):
            if M.free_symbols:
                delay = "" if t is None else f"  (tau = {t.delay.label()})"
                lines.append(f"  {name}(theta) = {sp.sstr(sp.Matrix(M).tolist())}{delay}")
        return "\n".join(lines)

    def to_json(self) -> dict:
        return {
            "parameters": [{"name": p.name, "kind": p.kind, "key": p.key, "label": p.label,
                            "nominal": float(p.nominal), "range": [float(p.lo), float(p.hi)]}
                           for p in self.uncertainty.parameters],
            "dependence": self.dependence.to_json(),
            "delays": [{"name": n, "range": [float(lo), float(hi)]}
                       for n, (lo, hi) in zip(self.delay_names, self.delay_bounds)],
            "entering": [{"label": a, "range": b, "enters": c} for a, b, c in self.entering()],
        }


@dataclass(frozen=True, eq=False)
class WithUncertainty:
    """What ``delaystab derive`` prints for a file stating uncertainty: the nominal
    derivation (`ErrorDDE`) and, after it, the uncertain error DDE's section (text), or its
    JSON under the key ``uncertainty``."""

    dde: error_dde.ErrorDDE
    uncertain: UncertainDDE

    def to_text(self) -> str:
        return self.dde.to_text() + "\n\n" + self.uncertain.to_text()

    def to_json(self) -> dict:
        return {**self.dde.to_json(), "uncertainty": self.uncertain.to_json()}

    def to_latex(self) -> str:
        return self.dde.to_latex()


def with_uncertainty(dde):
    """``dde`` with its file's uncertain error DDE beside it (`WithUncertainty`), or ``dde``
    itself when the file states no uncertainty."""
    if not getattr(dde.spec, "uncertainty", None):
        return dde
    return WithUncertainty(dde, derive_uncertain(dde.spec))


def derive_uncertain(spec: Network | RawSystem) -> UncertainDDE:
    """The uncertain error DDE of a spec whose file states uncertainty (`SpecError` when it
    has none, or has parameters without values)."""
    box = getattr(spec, "uncertainty", None)
    if not box:
        raise SpecError("the file states no uncertainty (delay ranges, weight intervals, "
                        "measurement errors)", file=spec.file, key="uncertainty")
    free = spec.free_symbols if isinstance(spec, Network) else set().union(
        spec.A.free_symbols, *[B.free_symbols | d.free_symbols for B, d in spec.delays])
    if free:
        names = ", ".join(sorted(s.name for s in free))
        raise SpecError(f"parameters {names} need values for a robust analysis (use --set)",
                        file=spec.file, key="parameters")
    if isinstance(spec, Network):
        net, gains = _symbolic_network(spec, box)
        dde = error_dde._derive_network(net, gains)
    else:
        dde = error_dde._derive_raw(_symbolic_raw(spec, box))
    return UncertainDDE(dataclasses.replace(dde, spec=spec), box)


def _symbolic_network(net: Network, box: Uncertainty):
    by_key = {p.key: p for p in box.parameters}
    edges = []
    for e in net.edges:
        delay = e.delay
        if e.key + ".tau" in by_key:
            delay = Delay(by_key[e.key + ".tau"].symbol)
        edges.append(dataclasses.replace(e, weight=_symbolic_weight(e.weight, e.key + ".weight",
                                                                    by_key), delay=delay))
    pinning = tuple((a, _symbolic_weight(K, f"coupling.pinning.{a}", by_key))
                    for a, K in net.pinning)
    gains = {p.name[len("delta["):-1]: 1 + p.symbol for p in box.parameters
             if p.kind == "measurement"}
    return dataclasses.replace(net, edges=tuple(edges), pinning=pinning), gains


def _symbolic_weight(W, key: str, by_key: dict) -> sp.ImmutableMatrix:
    """A weight or pinning gain with its uncertain values as symbols: a scalar interval
    (``KEY``) as w I, an entry's (``KEY[i][j]``, i <= j) symbol at (i, j) and (j, i) (the
    weight stays symmetric; it enters the error DDE linearly, seed eqs. 7, 8)."""
    n = W.shape[0]
    if key in by_key:
        return sp.ImmutableMatrix(sp.eye(n) * by_key[key].symbol)
    M = sp.Matrix(W)
    for i in range(n):
        for j in range(i, n):
            p = by_key.get(f"{key}[{i}][{j}]")
            if p is not None:
                M[i, j] = M[j, i] = p.symbol
    return sp.ImmutableMatrix(M)


def _symbolic_raw(raw: RawSystem, box: Uncertainty) -> RawSystem:
    by_key = {p.key: p for p in box.parameters}

    def matrix(M, key):
        M = sp.Matrix(M)
        if key in by_key:                        # a scalar c I given as one interval
            return sp.ImmutableMatrix(sp.eye(M.shape[0]) * by_key[key].symbol)
        for i in range(M.shape[0]):
            for j in range(M.shape[1]):
                p = by_key.get(f"{key}[{i}][{j}]")
                if p is not None:
                    M[i, j] = p.symbol
        return sp.ImmutableMatrix(M)
    delays = []
    for k, (B, d) in enumerate(raw.delays):
        key = f"system.delays[{k}]"
        p = by_key.get(key + ".tau")
        delays.append((matrix(B, key + ".B"), Delay(p.symbol) if p is not None else d))
    return dataclasses.replace(raw, A=matrix(raw.A, "system.A"), delays=tuple(delays))
