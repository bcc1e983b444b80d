"""What a certify request means, before any solve: a criterion named with its order, and
a switching network's request.

- `method_choices`: the criteria of the kernel's registry (`delaystab.kernel.CRITERIA`)
  with a programme for constant delays (the ``--method`` choices; the time-varying ones
  run with ``kind="time-varying"``);
- `resolve_methods`: ``method`` and ``order`` as the table's ``[(method, order)]`` (the
  criterion's default order when none is given; an order only for a criterion that has
  orders, and only one the trusted kernel proves);
- `certify_switching_network`: a `SwitchingNetwork` is certified by a common functional
  over its modes for arbitrary switching (`delaystab.lmi.switching`), range claims of the
  switched criteria only: a request for another kind of claim is refused.

Keys of the errors are the command line's option names (as `delaystab.certify`'s).
"""

from __future__ import annotations

from ..errors import NotCertifiable, SpecError  # noqa: F401 (NotCertifiable: documented)
from ..kernel import CRITERIA
from .default_table import check_methods


def method_choices() -> list[str]:
    """The criteria with a programme for constant delays, by name
    (`delaystab.kernel.constant_delay_methods`)."""
    from ..kernel import constant_delay_methods
    return constant_delay_methods()


def either(names) -> str:
    """``a``, ``a or b``, ``a, b or c``."""
    names = list(names)
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]


def resolve_methods(method: str | None, order: int | None) -> list[tuple] | None:
    """``[(method, order)]`` for one criterion (None: the default table). `SpecError`
    (``--method``, ``--order``) for an unknown criterion, an order without a criterion that
    has orders, or an order the kernel does not prove."""
    if method is not None and method not in CRITERIA:
        check_methods([(method, None)])                    # names the known criteria
    if order is not None and (method is None or not _orders(method)):
        ordered = [m for m in method_choices() if CRITERIA[m].orders]
        raise SpecError(f"applies to --method {either(ordered)} only (the default table runs "
                        "its own orders)", key="--order")
    if method is None:
        return None
    methods = [(method, _order(method, order) if _orders(method) else None)]
    check_methods(methods)
    return methods


def _orders(method: str) -> tuple:
    return CRITERIA[method].orders if method in CRITERIA else ()


def _order(method: str, order):
    return CRITERIA[method].default_order if order is None else order


def certify_switching_network(spec, *, values=None, methods=None, kinds=None, rate="file",
                              decay=None, l2=None, sparsity=None, solver: str = "auto",
                              tau_max=None, **_):
    """Certify a `SwitchingNetwork` for arbitrary switching among its modes (after
    ``values``, the ``--set`` parameters): a `SwitchingResult`. `SpecError` for a request of
    another kind of claim (``kinds``, a ``rate``, ``decay``, ``l2``, ``sparsity``) or a
    criterion that does not certify switching; `NotCertifiable` (an answer) when no
    reduced certificate of the switching exists."""
    from .switching import METHODS, certify_switching
    from ..spec.network_file import with_values
    from ..symbolic.switching import mode_systems
    for flag, given in (("--kind", kinds), ("--rate", None if rate == "file" else rate),
                        ("--decay", decay), ("--l2", l2 or None), ("--sparsity", sparsity)):
        if given is not None:
            raise SpecError("a switching network is certified by a common functional over its "
                            "modes (range claims for arbitrary switching): no other kind of "
                            "claim", key=flag)
    for method, _order in methods or ():
        if method in CRITERIA and not CRITERIA[method].switched:
            switched = [m for m in method_choices() if CRITERIA[m].switched]
            raise SpecError(f"a switching network: {either(switched)}", key="--method")
    net = with_values(spec, values) if values else spec
    return certify_switching(mode_systems(net), methods=methods or METHODS, solver=solver,
                             tau_max=tau_max, name=spec.name)


def not_certified(source, err: NotCertifiable, values=None):
    """The `NotCertified` answer of ``source`` (an `ErrorDDE`, a `LinearDDE` or a
    `SwitchingNetwork`) for the reason ``err``, at its nominal (largest) delay [s]."""
    from .result import NotCertified
    from ..model.switching import SwitchingNetwork
    if isinstance(source, SwitchingNetwork):
        from ..spec.network_file import largest_delay, with_values
        net = with_values(source, values) if values else source
        return NotCertified(source.name, largest_delay(net), str(err))
    num = source.numeric() if hasattr(source, "numeric") else source
    return NotCertified(getattr(source, "name", ""), max(num.taus, default=0.0), str(err))
