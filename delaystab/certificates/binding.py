"""Binding a proven certificate to a network or raw-system file (``delaystab verify CERT
MODEL``): is the theorem about the file's system, and does it cover every delay the file
declares?

Two comparisons, both exact:

- **the system**: the certificate's model and the file's exact model (`file_model`: the file
  re-derived the way ``certify`` converts it, `delaystab.model.exact_model.model_of`) must have the
  same states, number of delays, A, every B_k, the reference forcing (input delays and F_m)
  and the switching modes, entry by entry (`delaystab.kernel.first_difference`);
- **the scope**: the set of delays the theorem is proven for must contain what the file
  declares (`uncovered`). The file declares, per delay k, a constant delay c_k [s] or a
  time-varying one min_k <= tau_k(t) <= max_k with |tau_k'(t)| <= mu_k (mu_k unknown: no
  bound on the rate). A certificate's model has nominal delays c'_k and the theorem a kind:
  ``point`` proves the constant delays r c'_k (r = high), ``range`` every r in [low, high]
  (delays scaled together), ``delay-independent`` every set of constant delays, and
  ``time-varying`` (one delay) every tau(t) in [0, high c'_1] with tau'(t) <= mu
  (``tv-jensen``, ``tv-wirtinger``), |tau'(t)| <= mu (``tv-wirtinger-split``) or any rate
  (mu null). A constant delay is a time-varying one with tau' = 0, so a time-varying
  theorem covers a constant delay in its interval; a constant-delay theorem never covers a
  time-varying delay (x' = -x(t - tau(t)) is stable for every constant tau < pi/2 but not
  uniformly for every tau(t) <= 1.56 with no rate bound: Myshkis' 3/2 bound).

With ``tau`` (``verify --tau T``) the file is compared at its delays scaled together so that
the largest is T [s] exactly (the rational typed, `exact_delay`), each a constant delay (as
`delaystab.spec.network_file.at_factor` scales a file), and the words say so. Nothing here imports the
solving side (`delaystab.lmi`, cvxpy): the path of ``verify`` is the kernel, the file's
reading and derivation, and the exact model.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction

from ..errors import SpecError
from ..status import BindingStatus
from ..kernel import Model, first_difference
from ..model.exact_model import float_fraction
from ..model.switching import SwitchingNetwork

#: a delay typed on the command line: a decimal (with an optional exponent) or p/q
_DELAY_TEXT = re.compile(r"[0-9]{1,60}(\.[0-9]{0,60})?([eE][+-]?[0-9]{1,3})?|\.[0-9]{1,60}"
                         r"([eE][+-]?[0-9]{1,3})?|[0-9]{1,60}/[0-9]{1,60}")


def exact_delay(value, key: str = "--tau") -> Fraction:
    """A delay [s] exactly as given: text (``"0.1"`` is 1/10, ``"3/7"``, ``"1e-3"``), a
    Fraction or an int; a float by the package's one convention (`float_fraction`: 0.3 is
    3/10). `SpecError` (located at ``key``)
    unless it is a finite positive number (at most 60 digits per part, exponent at most 3
    digits)."""
    if isinstance(value, bool):
        raise SpecError(f"must be a positive delay [s], got {value!r}", key=key)
    if isinstance(value, str):
        text = value.strip()
        if not _DELAY_TEXT.fullmatch(text):
            raise SpecError(f"must be a positive delay [s] written as a decimal or p/q, got "
                            f"{value[:60]!r}", key=key)
        try:
            q = Fraction(text)
        except ZeroDivisionError:
            raise SpecError(f"must be a positive delay [s], got {text} (a zero denominator)",
                            key=key) from None
    elif isinstance(value, (int, float, Fraction)):
        try:                # a float by the package's one convention (0.3 is 3/10)
            q = float_fraction(value) if isinstance(value, float) else Fraction(value)
        except (ValueError, OverflowError):
            raise SpecError(f"must be a finite positive delay [s], got {value!r}",
                            key=key) from None
    else:
        raise SpecError(f"must be a positive delay [s], got {type(value).__name__}", key=key)
    if q <= 0:
        raise SpecError(f"must be a positive delay [s], got {value}", key=key)
    return q


def file_model(path, values: dict | None = None, forcing: bool = False) -> Model:
    """The exact model of a network or raw-system file as ``certify`` converts it, with
    parameter ``values``; with the reference forcing for a tracking claim (``forcing``); a
    switching network's switched model (`delaystab.model.exact_model.switched_model`). `SpecError`
    for a file that cannot be read or derived."""
    from ..model.exact_model import model_of, switched_model
    from ..spec.network_file import load, with_values
    from ..symbolic.error_dde import derive

    spec = load(path)
    switching = isinstance(spec, SwitchingNetwork)
    if switching:                               # the switched model of the modes
        if forcing:
            raise SpecError("a switching network has no tracking certificate", file=str(path))
        from ..symbolic.switching import mode_systems
        ddes = mode_systems(with_values(spec, values) if values else spec)
    else:
        ddes = (derive(spec, values),)
    for dde in ddes:
        missing = getattr(dde, "free_parameters", None)
        if missing:
            raise SpecError("parameters " + ", ".join(missing) + " need values (--set)",
                            file=str(path))
    try:
        return switched_model(ddes) if switching else model_of(ddes[0], forcing)
    except ValueError as err:
        raise SpecError(str(getattr(err, "problem", err)), file=str(path)) from None


def at_tau(model: Model, tau: Fraction) -> Model:
    """``model`` with every delay (modes' and reference forcing's included) scaled by
    tau / max_k c_k exactly, each a constant delay: the file "at tau"."""
    factor = Fraction(tau) / max(t for t, _, _ in model.delays)

    def delays(items):
        return tuple((t * factor, B, None) for t, B, _ in items)
    return Model(model.A, delays(model.delays),
                 tuple((s * factor, F) for s, F in model.forcing),
                 tuple((A, delays(d)) for A, d in model.modes))


def seconds(q: Fraction) -> str:
    """An exact delay [s] in words: its decimal when short, else p/q (~ its float)."""
    d = q.denominator
    while d % 2 == 0:
        d //= 2
    while d % 5 == 0:
        d //= 5
    if d == 1:
        for places in range(13):
            if (q * 10 ** places).denominator == 1:
                text = f"{q.numerator * 10 ** places // q.denominator:0{places + 1}d}"
                return text if not places else text[:-places] + "." + text[-places:]
    return f"{q} (~{float(q):.10g})"


def declared(model: Model) -> str:
    """The delays a file's model declares, in words."""
    K = len(model.delays)
    if all(v is None for _, _, v in model.delays):
        text = (f"the constant delay tau = {seconds(model.delays[0][0])} s" if K == 1 else
                "the constant delays tau_k = (" + ", ".join(seconds(t) for t, _, _ in
                                                          model.delays) + ") s")
    else:
        parts = []
        for k, (t, _, v) in enumerate(model.delays):
            name = "tau" if K == 1 else f"tau_{k + 1}"
            if v is None:
                parts.append(f"the constant delay {name} = {seconds(t)} s")
                continue
            rate = (f"no bound on {name}'(t)" if v[2] is None else
                    f"|{name}'(t)| <= {seconds(v[2])}")
            parts.append(f"a time-varying delay {seconds(v[0])} <= {name}(t) <= "
                         f"{seconds(v[1])} s with {rate}")
        text = ", ".join(parts)
    return text + (f", switching among {model.n_modes} modes" if model.modes else "")


def uncovered(result, model: Model) -> str | None:
    """Why the theorem of the kernel's ``result`` does not cover the delays ``model`` (the
    file's) declares, in words; None when it covers them (module docstring)."""
    th = result.theorem
    kind, rate = th["kind"], th["criterion"]["rate"]
    mine = [t for t, _, _ in result.model.delays]
    lo, hi = (None, None) if th["factors"] is None else (Fraction(f) for f in th["factors"])
    varying = [v for _, _, v in model.delays if v is not None]
    if kind == "time-varying":
        (c, _, v), h = model.delays[0], hi * mine[0]
        bound = "|tau'(t)|" if th["criterion"]["method"] == "tv-wirtinger-split" else "tau'(t)"
        proved = f"0 <= tau(t) <= {seconds(h)} s" + (
            " with no bound on tau'(t)" if rate is None else
            f" with {bound} <= {seconds(Fraction(rate))}")
        top = c if v is None else v[1]
        slower = v is None or rate is None or (v[2] is not None and v[2] <= Fraction(rate))
        if top > h or not slower:
            return (f"the certificate proves {proved}; the file declares {declared(model)}: "
                    "not covered")
        return None
    if varying:
        return (f"the certificate proves constant delays; the file declares "
                f"{declared(model)}: not covered")
    if kind == "delay-independent":
        return None
    ratios = {c / m for (c, _, _), m in zip(model.delays, mine)}
    if len(ratios) != 1:
        return (f"the certificate proves the delays r ({', '.join(seconds(m) for m in mine)}) "
                f"s scaled together; the file declares {declared(model)}, not on that ray: "
                "not covered")
    r = ratios.pop()
    if kind == "crossing-set":
        return _outside_stability_set(th["stability_set"], r, mine, model)
    if not lo <= r <= hi:
        ray = ", ".join(seconds(m) for m in mine)
        proved = (f"the constant delay tau = {seconds(hi * mine[0])} s" if kind == "point" and
                  len(mine) == 1 else
                  f"the constant delays tau_k = {seconds(hi)} ({ray}) s" if kind == "point" else
                  f"every constant delay tau in [{seconds(lo * mine[0])}, "
                  f"{seconds(hi * mine[0])}] s" if len(mine) == 1 else
                  f"the constant delays tau_k = r ({ray}) s for every r in [{seconds(lo)}, "
                  f"{seconds(hi)}]")
        return f"the certificate proves {proved}; the file declares {declared(model)}: not covered"
    return None


def _outside_stability_set(s: dict, r: Fraction, mine, model: Model) -> str | None:
    """Why the ray factor ``r`` of the file's delays is not in a proven stability interval of
    a crossing-set theorem (``stability_set``: pieces of the ray with their count of
    unstable roots, each end an enclosure [lo, hi] of a crossing factor); None when it is:
    strictly between a piece's ends (past the upper end of its lower enclosure, before the
    lower end of its upper one), or r = 0 where the set is closed at 0."""
    stable = []
    for i, p in enumerate(s["pieces"]):
        if p["unstable_roots"]:
            continue
        lo = Fraction(p["from"][1])
        hi = None if p["to"] is None else Fraction(p["to"][0])
        stable.append((lo, hi))
        if (lo < r or (i == 0 and r == 0 and s["stable_at_zero"])) and (hi is None or r < hi):
            return None
    ray = ", ".join(seconds(m) for m in mine)
    where = " U ".join(f"({float(lo):.10g}, {'inf' if hi is None else f'{float(hi):.10g}'})"
                       for lo, hi in stable) or "no interval"
    return (f"the certificate proves stability for the constant delays tau_k = r ({ray}) s, "
            f"r in {where}; the file declares {declared(model)}: not covered")


def exactly_covered(result, model: Model) -> bool:
    """Whether the theorem proves exactly the file's delays (a point claim at them), not a
    wider set."""
    th = result.theorem
    return th["kind"] == "point" and all(
        c == Fraction(th["factors"][1]) * m
        for (c, _, _), (m, _, _) in zip(model.delays, result.model.delays))


def system_difference(mine: Model, theirs: Model) -> str | None:
    """The first difference between a certificate's system and a file's (states, number of
    delays, A, B_k, forcing, modes), the delay values left to `uncovered`; None when equal."""
    if mine.n != theirs.n or len(mine.delays) != len(theirs.delays) or \
            len(mine.modes) != len(theirs.modes):
        return first_difference(mine, theirs)

    def delays(items, like):
        return tuple((t, B, v) for (_, B, _), (t, _, v) in zip(items, like))
    aligned = Model(mine.A, delays(mine.delays, theirs.delays), mine.forcing,
                    tuple((A, delays(d, theirs.delays)) for A, d in mine.modes))
    return first_difference(aligned, theirs)


@dataclass(frozen=True)
class Binding:
    """A certificate against a file: ``difference`` the first difference of the systems
    (None: the same), ``uncovered`` why the theorem does not cover the file's declared
    delays (None: it does), ``declared`` those delays in words, ``exact`` whether the theorem
    proves exactly them (not a wider set), ``tau`` the largest delay [s] the file was scaled
    to (None: as the file declares)."""

    difference: str | None
    uncovered: str | None
    declared: str
    exact: bool
    tau: Fraction | None = None

    @property
    def status(self) -> BindingStatus:
        """COVERS, OTHER_SYSTEM (``difference``) or NOT_COVERED (``uncovered``)."""
        if self.difference is not None:
            return BindingStatus.OTHER_SYSTEM
        return BindingStatus.NOT_COVERED if self.uncovered is not None else BindingStatus.COVERS

    @property
    def ok(self) -> bool:
        """``status.ok``: the certificate is about this file and covers its delays."""
        return self.status.ok

    def to_text(self, file: str) -> str:
        at = "" if self.tau is None else (f" at tau = {seconds(self.tau)} s, all link delays "
                                          "scaled together")
        if self.difference is not None:
            return (f"NOT the system of {file}{at}: in the certificate {self.difference} as in "
                    "the file")
        if self.uncovered is not None:
            return (f"the system of {file}{at} (the same matrices), but NOT covering the delays "
                    f"it declares: {self.uncovered}")
        system = "exactly" if self.tau is None else "(the same matrices)"
        wider = "" if self.exact else " (the theorem covers more)"
        return (f"the system of {file}{at} {system}, and the delays it declares, "
                f"{self.declared}, covered{wider}")


def bind(result, model: Model, tau: Fraction | None = None) -> Binding:
    """The `Binding` of the kernel's ``result`` (a proven or unproven certificate) to the
    file model ``model`` (already scaled to ``tau`` when given)."""
    difference = system_difference(result.model, model)
    gap = None if difference is not None else uncovered(result, model)
    return Binding(difference, gap, declared(model),
                   difference is None and gap is None and exactly_covered(result, model), tau)
