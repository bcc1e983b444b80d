"""The criteria the kernel proves, in one registry (`CRITERIA`), as scipy's ``METHODS``
serves ``solve_ivp``.

Each entry is a `Criterion`: the name a certificate gives it (``criterion.method``), its
printed label, the orders and the kinds of claim (`KINDS`) it takes, whether it takes a rate
bound, a decay rate, an L2 gain or a switched model, and the builder of its matrix
inequalities (`delaystab.kernel.program.Program`). Everything that names criteria reads
this: the checker (what a certificate may claim, the programme a piece is proven with, the
theorem's wording of the rate), the solving side `delaystab.lmi` (the programmes it solves,
the rows' labels, the default table, switching) and the command line's ``--method``
choices. A new criterion is one module of the kernel (its programme) and one entry here.

The explicit consensus certificate (`consensus`), the crossing set (`crossing_set`) and the
robust claim (`robust`: one functional over a box's vertices) are criteria without a
programme here (``build`` None): their proofs are their own.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Callable

from .bessel_legendre import program as bessel_legendre
from .delay_independent import program as delay_independent
from .multiple_delay import program as coupled_bessel_legendre
from .time_varying import program as time_varying

#: The kinds of claim a certificate states (the shapes of the checker's theorems).
KINDS = ("point", "range", "time-varying", "delay-independent", "crossing-set")
#: The largest order the kernel proves of a criterion with orders.
MAX_ORDER = 10
#: The criteria proven without a programme (by the checker's own branches; the robust claim by
#: `delaystab.kernel.robust.check`, its programme built on its own model).
EXPLICIT, CROSSING_SET, ROBUST = "consensus-explicit", "crossing-set", "robust-jensen"


@dataclass(frozen=True)
class Criterion:
    """One criterion of the registry.

    name: ``criterion.method`` in a certificate.
    label: as printed, ``{order}`` standing for the order.
    kinds: the kinds of claim (`KINDS`) it proves.
    build: (system, ops, order, rate, l2) -> `Program`, its matrix inequalities (None: proven
        otherwise, by the checker's own branch).
    orders: the orders it takes in ``criterion.order`` (empty: the order is null).
    default_order: the order when none is asked.
    rate: the rate bound it takes, ``"one-sided"`` (tau'(t) <= mu) or ``"two-sided"``
        (|tau'(t)| <= mu), null meaning any rate unless rate_required (None: no rate bound,
        the rate is null).
    rate_required: a rate bound must be stated.
    decay: it proves a decay rate at a point.
    l2: it proves an L2-gain bound at a point.
    switched: it proves a switched model's claims (one functional, a "Phi" block per mode,
        `switching`).
    hierarchy: a member of the Bessel-Legendre hierarchy (its decision matrices embed into a
        higher order's, `delaystab.lmi.hierarchy`).
    fixed_order: its order in that hierarchy when it takes no order (Jensen 0, Wirtinger 1).

    The checker reads neither label, default_order, hierarchy nor fixed_order: they are the
    solving side's data, kept here so that a criterion is one entry.
    """

    name: str
    label: str
    kinds: tuple[str, ...]
    build: Callable | None = None
    orders: range = range(0)
    default_order: int | None = None
    rate: str | None = None
    rate_required: bool = False
    decay: bool = False
    l2: bool = False
    switched: bool = False
    hierarchy: bool = False
    fixed_order: int | None = None

    def program(self, system, ops, order=None, rate=None, l2: bool = False):
        """Its programme for ``system`` in the backend ``ops`` (`BallOps`, `IntervalOps`, the
        solvers' floats): at ``order`` (default `default_order`), for the rate bound
        ``rate`` (exact; None: any rate), its L2-gain variant with ``l2``."""
        if self.build is None:
            raise ValueError(f"the criterion {self.name} has no matrix-inequality programme")
        return self.build(system, ops, self.default_order if order is None else order,
                          None if rate is None else Fraction(rate), l2)


_ORDERS = range(MAX_ORDER + 1)
_CONSTANT = ("point", "range")

#: name -> `Criterion`, in the order the checker's messages and the choices list them
CRITERIA = {c.name: c for c in (
    Criterion("delay-independent", "delay-independent", ("delay-independent",),
              lambda s, ops, order, rate, l2: delay_independent(s, ops)),
    Criterion("jensen", "Jensen (BL N=0)", _CONSTANT,
              lambda s, ops, order, rate, l2: bessel_legendre(s, ops, 0, l2),
              decay=True, l2=True, switched=True, hierarchy=True, fixed_order=0),
    Criterion("wirtinger", "Wirtinger (BL N=1)", _CONSTANT,
              lambda s, ops, order, rate, l2: bessel_legendre(s, ops, 1, l2),
              decay=True, l2=True, switched=True, hierarchy=True, fixed_order=1),
    Criterion("bessel-legendre", "Bessel-Legendre N={order}", _CONSTANT,
              lambda s, ops, order, rate, l2: bessel_legendre(s, ops, order, l2),
              orders=_ORDERS, default_order=2, decay=True, l2=True, switched=True,
              hierarchy=True),
    Criterion("coupled-bessel-legendre", "coupled BL N={order}", _CONSTANT,
              lambda s, ops, order, rate, l2: coupled_bessel_legendre(s, ops, order, l2=l2),
              orders=_ORDERS, default_order=2),
    Criterion("tv-jensen", "Jensen + RCC", ("time-varying",),
              lambda s, ops, order, rate, l2: time_varying(s, ops, "jensen", "none", rate),
              rate="one-sided"),
    Criterion("tv-wirtinger", "Wirtinger + RCC", ("time-varying",),
              lambda s, ops, order, rate, l2: time_varying(s, ops, "wirtinger", "whole", rate),
              rate="one-sided"),
    Criterion("tv-wirtinger-split", "Wirtinger + RCC, split", ("time-varying",),
              lambda s, ops, order, rate, l2: time_varying(s, ops, "wirtinger", "split", rate),
              rate="two-sided", rate_required=True),
    Criterion(EXPLICIT, "explicit (LaSalle)", ("delay-independent",)),
    Criterion(CROSSING_SET, "crossing-set", ("crossing-set",)),
    Criterion(ROBUST, "robust Jensen (vertices)", ()),    # its own format: `robust`
)}


def criteria_for(kind: str) -> tuple[Criterion, ...]:
    """The criteria that prove claims of ``kind``, in registry order."""
    return tuple(c for c in CRITERIA.values() if kind in c.kinds)


def constant_delay_methods() -> list[str]:
    """The criteria with a programme for constant delays, by name (``certify --method``;
    the time-varying ones run with ``--kind time-varying``)."""
    return [c.name for c in CRITERIA.values() if c.build is not None
            and {"point", "range", "delay-independent"} & set(c.kinds)]
