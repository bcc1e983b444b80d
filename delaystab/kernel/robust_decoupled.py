"""The decoupled robust claim (``"functional": "decoupled"``): a robust system that is the
direct sum of its restrictions to groups of states, proven block by block.

The theorem. Let G_1..G_J partition the states 0..n-1 and let every monomial matrix of A
and of every B_k have M[i, j] = 0 exactly whenever i and j lie in different groups. Then for
every theta in the box and every delays tau_k, A(theta) and B_k(theta) are block diagonal
in the coordinates (x_G1, .., x_GJ) (a sum of block-diagonal matrices), so the DDE
x' = A x + sum_k B_k x(t - tau_k) is J independent DDEs x_Gj' = A_j x_Gj +
sum_k B_{k,j} x_Gj(t - tau_k), A_j = A[G_j, G_j], B_{k,j} = B_k[G_j, G_j], over the same box
and delays. If each restricted system is proven by a robust certificate at factor r_j
(`delaystab.kernel.robust`: a functional V_j with V_j >= eps_j |x_Gj|^2 and
V_j' <= -eps_j |x_Gj|^2 for every theta in the box and every tau_k in [0, r_j c_k]), then at
r = min_j r_j the functional V = sum_j V_j of the whole state has V >= min eps_j |x|^2 and
V' <= -min eps_j |x|^2: the whole system is asymptotically stable for every theta in the box
and every tau_k in [0, r c_k] (equivalently: a direct sum is stable iff every summand is).

The kernel reads the whole model (box, monomials, delays: `delaystab.kernel.robust`'s
reader), the partition ``groups`` (each a sorted non-empty list, disjoint, covering), checks
every cross-group entry of every monomial matrix is exactly 0, computes each group's
restriction itself and requires each part's stated model to equal it exactly (box, delays,
rates, every monomial matrix; a monomial absent stands for 0), proves every part with the
ordinary check, and requires the stated factor to be the least of the parts' factors.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from .model import FormatError, rational

#: the functional of the decoupled claim
FUNCTIONAL = "decoupled"
#: the functionals a part may state (not decoupled, not the consensus one: its theorem is
#: not stability of the part)
PART_FUNCTIONALS = ("jensen-vertices", "bessel-legendre-vertices", "jensen-rcc-vertices")


def restrict(system, group):
    """The robust system of ``system`` (a `RobustSystem`) on the states ``group``."""
    ix = np.ix_(list(group), list(group))
    return type(system)(len(group), system.names, system.lo, system.hi,
                        tuple((m, C[ix]) for m, C in system.A),
                        tuple(tuple((m, C[ix]) for m, C in b) for b in system.B),
                        system.c, system.labels, system.rates)


def decoupled(system, groups) -> bool:
    """Whether every monomial matrix of A and every B_k is exactly 0 between groups."""
    where = np.zeros(system.n, dtype=int)
    for j, g in enumerate(groups):
        where[list(g)] = j
    cross = where[:, None] != where[None, :]
    return all(not any(C[cross]) for b in (system.A,) + tuple(system.B) for _, C in b)


def same(a, b) -> bool:
    """Whether two robust systems are the same model exactly (absent monomial = 0)."""
    def terms(monomials):
        return {frozenset(m): C for m, C in monomials if any(C.flat)}
    def equal(x, y):
        tx, ty = terms(x), terms(y)
        return tx.keys() == ty.keys() and all(np.array_equal(tx[k], ty[k]) for k in tx)
    return (a.n, a.names, a.lo, a.hi, a.c, a.labels, a.rates, len(a.B)) == \
        (b.n, b.names, b.lo, b.hi, b.c, b.labels, b.rates, len(b.B)) and \
        equal(a.A, b.A) and all(equal(x, y) for x, y in zip(a.B, b.B))


def read_groups(value, n) -> tuple:
    """The partition of 0..n-1 stated as ``groups``, read strictly."""
    if not isinstance(value, list) or not 2 <= len(value) <= n:
        raise FormatError(f"groups: expected a list of 2..{n} groups of states")
    seen: set = set()
    for j, g in enumerate(value):
        if not isinstance(g, list) or not g or not all(
                isinstance(i, int) and not isinstance(i, bool) and 0 <= i < n for i in g) \
                or g != sorted(set(g)):
            raise FormatError(f"groups[{j}]: expected a sorted non-empty list of distinct "
                              f"state indices in 0..{n - 1}")
        if seen & set(g):
            raise FormatError(f"groups[{j}]: the groups must be disjoint")
        seen |= set(g)
    if len(seen) != n:
        raise FormatError(f"groups: every state 0..{n - 1} must be in a group")
    return tuple(tuple(g) for g in value)


def check(data, read_system, read_part, check_part, statement, work, most):
    """(verified, theorem, failed, blocks, system, factor) of a decoupled certificate:
    ``read_system(data)`` the whole model, ``read_part`` / ``check_part`` the ordinary
    reader and check of one part, ``statement(system, r)`` what the whole system's claim
    says, ``work(system, part)`` one part's proof work (blocks x rows^3), at most ``most``
    for all parts together, refused before any is proven (module docstring)."""
    for key in data:
        if key not in ("format", "box", "delays", "model", "factor", "name", "functional",
                       "groups", "parts"):
            raise FormatError(f"robust certificate: unknown key {str(key)[:60]!r}")
    system = read_system(data)
    groups = read_groups(data.get("groups"), system.n)
    r = rational(data.get("factor"), "factor")
    parts = data.get("parts")
    if not isinstance(parts, list) or len(parts) != len(groups):
        raise FormatError("parts: expected one robust certificate per group")
    read = []
    for j, part in enumerate(parts):
        if not isinstance(part, dict) or part.get("functional", "jensen-vertices") not in \
                PART_FUNCTIONALS:
            raise FormatError(f"parts[{j}]: expected a robust certificate of one of "
                              + ", ".join(PART_FUNCTIONALS))
        try:
            read.append(read_part(part)[:2])
        except FormatError as err:
            raise FormatError(f"parts[{j}].{err}") from None
    if sum(work(stated, part) for (stated, _), part in zip(read, parts)) > most:
        raise FormatError(f"parts: more proof work than the kernel does ({most:.0e})")
    results = [(stated, r_j, check_part(part)) for (stated, r_j), part in zip(read, parts)]
    checks = [("the states' groups decouple every monomial matrix", decoupled(system, groups))]
    for j, (g, (stated, r_j, res)) in enumerate(zip(groups, results)):
        checks.append((f"part {j}: its model is the restriction to its group",
                       same(stated, restrict(system, g))))
        checks += [(f"part {j}: {name}", False) for name in res.failed]
    rs = [r_j for _, r_j, _ in results]
    checks.append(("the factor is the least of the parts' factors", r > 0 and r == min(rs)))
    failed = tuple(name for name, ok in checks if not ok)
    vertices = sum(res.theorem["vertices"] for _, _, res in results)
    theorem = {"statement": statement(system, r) + (
        f": the direct sum of {len(groups)} decoupled blocks of "
        + ", ".join(str(len(g)) for g in groups) + " states, each proven by its own "
        f"Lyapunov-Krasovskii functional ({vertices} vertex blocks in all), V the sum of "
        "theirs"), "delays": [{"label": lab, "max": str(r * c)}
                              for lab, c in zip(system.labels, system.c)],
        "box": [{"name": n, "lo": str(a), "hi": str(b)}
                for n, a, b in zip(system.names, system.lo, system.hi)],
        "vertices": vertices, "order": None, "groups": [list(g) for g in groups]}
    blocks = len(checks) + sum(res.blocks for _, _, res in results)
    return not failed, theorem, failed, blocks, system, Fraction(r)
