"""The whole loop in the sliding phase: the error DDE together with the two modes its
derivation sets aside, the sliding surface's and the boundary layer's.

The error DDE (`delaystab.symbolic.error_dde`, seed eqs. 24-28) takes eps_i' = 0 on the
surface (eq. 20). The loop does not start there: for agent i with eps_i = zeta1_i +
int zeta2_i (eq. 9), the surface s_i = eps_i' + lambda eps_i and the corrected law, for
which s_i' = -K sigma(s_i) exactly (eq. 13; `smc.closed_loop_sliding_rate`),

    eps_i' = zeta1_i' + zeta2_i            (the derivative of eq. 9)
           = s_i - Lambda eps_i            (the surface's definition solved for eps_i')
    s_i'   = -(K / phi) s_i                (inside a boundary layer phi > 0: sigma =
                                            tanh(s / phi) = s / phi + O((s / phi)^3))

and zeta2 = -(A zeta1 + sum_k B_k zeta1(t - tau_k) + d) by the error DDE's own reading of
eq. 8 (there zeta1' = -zeta2). So, with x = (zeta1, eps, s) stacked agent-major and
Lambda, K diagonal per joint (the same for every agent),

    zeta1' = A zeta1 + sum_k B_k zeta1(t - tau_k) + d - Lambda eps + s
    eps'   =                                          - Lambda eps + s
    s'     =                                                 - (K / phi) s

(without a boundary layer, phi = 0, s is 0 once the surface is reached and the loop is the
first two rows). The matrices are block upper triangular, so the characteristic matrix is
too and det Delta_loop(s) = det Delta_DDE(s) prod_m (s + lambda_m)^p (s + K_m / phi)^p: the
loop's roots are the error DDE's, -lambda_m and -K_m / phi (each p times). Its slowest mode
is the largest of the DDE's spectral abscissa, -min lambda_m and -min K_m / phi; the error
DDE alone describes the loop only when it is the slowest (`slowest_mode`). The seed's
step to eq. 24 is the special case eps = 0, s = 0 (`delaystab.proofs.sliding_loop` checks
this reduction and the triangular form symbolically).

The seed-literal law (eqs. 11-12 as printed) does not give s' = -K sigma, so there is no
such sliding phase to model: `sliding_loop` returns None for it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..model.dde import DelayTerm, LinearDDE
from ..model.exact_numbers import exact_value

#: Names of the loop's three kinds of mode, as `slowest_mode` reports them.
COUPLING, SURFACE, LAYER = "coupling (error DDE)", "sliding surface (-lambda)", \
    "boundary layer (-K/phi)"


@dataclass(frozen=True)
class SlidingLoop:
    """The loop's linear sliding-phase DDE x' = A x + sum_k B_k x(t - tau_k) (+ the error
    DDE's forcing in the zeta1 rows), x = (zeta1, eps[, s]), as exact sympy matrices.

    Attributes
    ----------
    A, Bs: the loop's matrices (sympy), 2 p n or 3 p n square.
    delays: the error DDE's delays (`delaystab.model.delay.Delay`), one per B_k.
    lam, K: the controller's gains per joint [1/s], [1/s^2]; phi: its boundary layer (0:
        sign(s), then s = 0 in the sliding phase and the loop has no s rows).
    agents: p; dof: n.
    """

    A: sp.ImmutableMatrix
    Bs: tuple
    delays: tuple
    lam: tuple
    K: tuple
    phi: float
    agents: int
    dof: int

    @property
    def modes(self) -> list[tuple[str, float]]:
        """The loop's roots besides the error DDE's [1/s]: (kind, rate), each p times."""
        out = [(SURFACE, -float(v)) for v in self.lam]
        if self.phi > 0:
            out += [(LAYER, -float(k) / self.phi) for k in self.K]
        return out

    def numeric(self) -> LinearDDE:
        """The loop as a float `LinearDDE` (for its spectrum; no forcing)."""
        A = np.array(self.A.evalf(), dtype=float)
        terms = tuple(DelayTerm(np.array(B.evalf(), dtype=float), d)
                      for B, d in zip(self.Bs, self.delays))
        return LinearDDE(A=A, terms=terms, name="sliding-phase loop")


def sliding_loop(dde, controller=None) -> SlidingLoop | None:
    """The whole loop's sliding-phase model of an `ErrorDDE` derived from a network file
    with robots and a controller (module docstring), or None: a raw system, no controller,
    or the seed-literal law. ``controller``: a `delaystab.model.setup.Controller` to use
    instead of the file's (then no robot is needed: the model holds only its gains)."""
    spec = getattr(dde, "spec", None)
    setup = getattr(spec, "setup", None)
    c = controller
    if c is None:
        c = getattr(setup, "controller", None)
        if not getattr(setup, "has_robots", False):
            return None
    if c is None or c.law != "corrected" or not hasattr(spec, "agents"):
        return None
    p, n = len(spec.agents), spec.dof
    N = p * n
    lam = sp.diag(*[exact_value(v) for v in c.lam] * p)
    phi = float(c.boundary_layer)
    I, Z = sp.eye(N), sp.zeros(N, N)
    A = sp.Matrix(dde.A)
    if phi > 0:
        gain = sp.diag(*[exact_value(k) / exact_value(phi) for k in c.K] * p)
        top = sp.BlockMatrix([[A, -lam, I], [Z, -lam, I], [Z, Z, -gain]]).as_explicit()
        blocks = 3
    else:
        top = sp.BlockMatrix([[A, -lam], [Z, -lam]]).as_explicit()
        blocks = 2
    Bs = []
    for term in dde.terms:
        B = sp.zeros(blocks * N, blocks * N)
        B[:N, :N] = term.B
        Bs.append(sp.ImmutableMatrix(B))
    return SlidingLoop(sp.ImmutableMatrix(top), tuple(Bs), tuple(t.delay for t in dde.terms),
                       tuple(float(v) for v in c.lam), tuple(float(k) for k in c.K), phi, p, n)


def slowest_mode(loop: SlidingLoop | None, abscissa: float) -> tuple[float, str]:
    """(rate [1/s], kind) of the loop's slowest mode given the error DDE's spectral
    abscissa at the delay in question (the loop's roots are the union, module docstring);
    without a loop model, the error DDE's."""
    candidates = [(float(abscissa), COUPLING)] + \
        ([] if loop is None else [(rate, kind) for kind, rate in loop.modes])
    return max(candidates, key=lambda m: m[0])
