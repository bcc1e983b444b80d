"""The tunable gains of a network file, with their structure kept.

A coupling weight Lambda_ij (or a pinning gain K_i) of the file is one of
- ``scalar``: w I (the file wrote one number): one parameter, w;
- ``diagonal``: diag(w_1 .. w_n): n parameters;
- ``full``: a symmetric positive-definite matrix W: one parameter, the factor c of c W
  (scaling keeps W's shape and positive definiteness; its entries are not tuned apart).
Every parameter is bounded: positive (at least ``max_gain`` / 1000, so that no link is cut
and the graph keeps its consensus mode) and at most ``max_gain`` for the matrix's largest
eigenvalue (actuators are finite). The error DDE (seed eqs. 24-28) is linear in the weights
and the pinning gains, so the systems over the parameters form an affine family
(`delaystab.gain_design.family.AffineFamily`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..errors import SpecError
from ..model.exact_numbers import exact_value

TUNE = ("weights", "pinning", "lambda", "all")


@dataclass(frozen=True)
class Gain:
    """One parameter: ``kind`` weight | pinning, ``where`` the edge index or the agent,
    ``structure`` scalar | diagonal | full, ``entry`` the joint of a diagonal entry, the
    file's value ``value`` (for ``full``: 1, the factor of the file's matrix ``base``),
    ``key`` the path of the matrix in the file."""

    name: str
    kind: str
    where: object
    structure: str
    entry: int | None
    value: float
    upper: float
    key: str
    base: tuple | None = None


def _structure(W: sp.Matrix) -> str:
    n = W.shape[0]
    off = any(W[i, j] != 0 for i in range(n) for j in range(n) if i != j)
    if off:
        return "full"
    return "scalar" if all(W[i, i] == W[0, 0] for i in range(n)) else "diagonal"


def _gains_of(label, kind, where, W, key, max_gain) -> list[Gain]:
    if W.free_symbols:
        raise SpecError(f"{label}: has parameters {', '.join(sorted(map(str, W.free_symbols)))}: "
                        "give them values (--set) to design", key="--tune")
    M = np.array(W.evalf(), dtype=float)
    s = _structure(W)
    if s == "scalar":
        return [Gain(label, kind, where, s, None, float(M[0, 0]), max_gain, key)]
    if s == "diagonal":
        return [Gain(f"{label}[{k}]", kind, where, s, k, float(M[k, k]), max_gain, key)
                for k in range(M.shape[0])]
    top = float(np.linalg.eigvalsh(M).max())
    return [Gain(f"{label} (factor)", kind, where, s, None, 1.0, max_gain / top, key,
                 tuple(map(tuple, M)))]


def tunable(net, tune: str, max_gain: float) -> list[Gain]:
    """The parameters ``tune`` names (`TUNE`; ``lambda`` has none here: the surface gain
    does not enter the error DDE, see `delaystab.gain_design`), in the file's order."""
    if tune not in TUNE:
        raise SpecError(f"unknown {tune!r}: one of {', '.join(TUNE)}", key="--tune")
    if not (isinstance(max_gain, (int, float)) and np.isfinite(max_gain) and max_gain > 0):
        raise SpecError(f"must be a positive number, got {max_gain!r}", key="--max-gain")
    out: list[Gain] = []
    if tune in ("weights", "all"):
        for k, e in enumerate(net.edges):
            out += _gains_of(e.label, "weight", k, e.weight, e.key or f"coupling.edges[{k}]",
                             max_gain)
    if tune in ("pinning", "all"):
        for agent, K in net.pinning:
            out += _gains_of(f"pinning {agent}", "pinning", agent, K,
                             f"coupling.pinning.{agent}", max_gain)
    return out


def bounds(gains) -> tuple[np.ndarray, np.ndarray]:
    upper = np.array([g.upper for g in gains])
    lower = np.array([g.upper * 1e-3 for g in gains])
    return lower, upper


def _matrix(gains, p, n) -> sp.ImmutableMatrix:
    g = gains[0]
    if g.structure == "scalar":
        return sp.ImmutableMatrix(sp.eye(n) * exact_value(float(p[0])))
    if g.structure == "diagonal":
        return sp.ImmutableMatrix(sp.diag(*[exact_value(float(v)) for v in p]))
    c = exact_value(float(p[0]))
    return sp.ImmutableMatrix(sp.Matrix(g.base).applyfunc(
        lambda x: exact_value(float(x))) * c)


def _groups(gains, p):
    """{(kind, where): (gains, their values)} in order."""
    out: dict = {}
    for g, v in zip(gains, p):
        out.setdefault((g.kind, g.where), ([], []))
        out[(g.kind, g.where)][0].append(g)
        out[(g.kind, g.where)][1].append(v)
    return out


def apply(net, gains, p):
    """The network with the parameters ``p`` in place of the file's gains."""
    edges = list(net.edges)
    pinning = dict(net.pinning)
    for (kind, where), (gs, vs) in _groups(gains, p).items():
        if kind == "weight":
            edges[where] = dataclasses.replace(edges[where],
                                               weight=_matrix(gs, vs, net.dof))
        else:
            pinning[where] = _matrix(gs, vs, net.dof)
    return dataclasses.replace(net, edges=tuple(edges),
                               pinning=tuple((a, pinning[a]) for a, _ in net.pinning))


def value_changes(data, gains, p, n: int) -> list[tuple[list, object]]:
    """The (path, value) pairs that write ``p`` into the file whose plain YAML data is
    ``data`` (`delaystab.spec.yaml_edit.edit` writes them; ``n`` the joints per agent), each gain
    in the form the file gives it: one number where the file has a number (a scalar
    weight, w I), a list where it has a list (the diagonal), a matrix where it has a matrix
    (a scalar or diagonal gain as its diagonal matrix, a full one as c times the file's)."""
    from ..sweeps.axes import split_path
    out = []
    for (kind, where), (gs, vs) in _groups(gains, p).items():
        g = gs[0]
        keys = split_path(g.key) + ([] if kind == "pinning" else ["weight"])
        if g.structure == "scalar":
            W = float(vs[0]) * np.eye(n)
        elif g.structure == "diagonal":
            W = np.diag([float(v) for v in vs])
        else:
            W = np.array(g.base, dtype=float) * float(vs[0])
        here = data
        for k in keys:
            here = here[k]
        if isinstance(here, list) and here and isinstance(here[0], list):
            value = [[float(x) for x in row] for row in W]
        elif isinstance(here, list):
            value = [float(x) for x in np.diag(W)]
        else:
            value = float(W[0, 0])
        out.append((keys, value))
    return out


def family_of(net, gains, p0=None):
    """The `delaystab.gain_design.family.AffineFamily` of the network's error DDE over ``gains``
    (seed eqs. 24-28 derived at each parameter vector, `AffineFamily.from_function`), from the
    file's values (or ``p0``) inside the box of `bounds`, the network's consensus dimension
    kept for every p."""
    from ..symbolic.error_dde import derive
    from .family import AffineFamily
    lower, upper = bounds(gains)
    p0 = np.clip(np.array([g.value for g in gains] if p0 is None else p0, dtype=float),
                 lower, upper)
    base = derive(net).numeric()
    return AffineFamily.from_function(lambda p: derive(apply(net, gains, p)).numeric(), p0,
                                      tuple(g.name for g in gains), lower, upper,
                                      consensus_dimension=base.consensus_dimension,
                                      name=net.name)
