"""The criteria registry (`delaystab.kernel.CRITERIA`) is the one list of criteria: the
checker, the solving side (programmes, labels, switching) and ``certify --method`` read
it, so a criterion registered there is certified, printed, offered and proven with no
other change."""

from dataclasses import replace

import pytest

import delaystab
from delaystab.kernel import CRITERIA, FormatError, check, criteria_for

import certs
from conftest import EXAMPLES
from test_kernel import _rehash

#: a scalar x' = -x(t - tau): Jensen certifies tau < sqrt(2) (the exact margin is pi/2)
SCALAR = delaystab.LinearDDE.from_matrices([[0.0]], [([[-1.0]], 1.0)])


@pytest.fixture
def copy_of_jensen(monkeypatch):
    """Jensen's entry under a new name (none of its flags: a plain point/range criterion)."""
    entry = replace(CRITERIA["jensen"], name="jensen-copy", label="Jensen copy", decay=False,
                    l2=False, switched=False, hierarchy=False, fixed_order=None)
    monkeypatch.setitem(CRITERIA, entry.name, entry)
    return entry


def test_a_registered_criterion_is_certified_printed_offered_and_proven(copy_of_jensen):
    from delaystab.lmi.request import method_choices
    from delaystab.lmi.default_table import check_methods
    from delaystab.lmi.table import certify

    assert "jensen-copy" in method_choices()
    check_methods([("jensen-copy", None)])                      # a known criterion now
    report = certify(SCALAR, methods=[("jensen-copy", None)], kinds=("point",))
    row = next(r for r in report.rows if r.certificate is not None)
    assert row.label == "Jensen copy"
    assert row.tau_certified == pytest.approx(2 ** 0.5, rel=1e-3)  # Jensen's value
    data = row.certificate.to_json()
    assert data["criterion"] == {"method": "jensen-copy", "order": None, "rate": None}
    result = check(data)
    assert result.proven and result.theorem["criterion"]["method"] == "jensen-copy"


def test_an_unregistered_criterion_is_refused(copy_of_jensen):
    from delaystab.lmi.table import certify
    data = next(r.certificate.to_json() for r in certify(SCALAR, methods=[("jensen-copy", None)],
                                                          kinds=("point",)).rows
                if r.certificate is not None)
    del CRITERIA["jensen-copy"]
    with pytest.raises(FormatError, match="does not prove a 'point' claim"):
        check(data)


def test_the_checker_takes_the_kinds_orders_and_rates_of_the_registry():
    """Each kind is proven by exactly the criteria that name it; an order only where the
    registry lists orders; a rate bound only where it takes one."""
    corpus = certs.corpus(EXAMPLES)
    for label, kind, method in (("point", "point", "wirtinger"),
                                ("tv-one-sided", "time-varying", "tv-jensen")):
        for other in CRITERIA.values():
            data = _rehash(corpus[label])
            data["kind"], data["criterion"]["method"] = kind, other.name
            data["criterion"]["order"] = other.orders[0] if other.orders else None
            data["criterion"]["rate"] = data["criterion"]["rate"] if other.rate else None
            if kind not in other.kinds:
                with pytest.raises(FormatError, match="does not prove"):
                    check(data)
            else:
                check(data)                                     # read; proven or not
    data = _rehash(corpus["point"])
    data["criterion"]["order"] = 2                              # jensen takes no order
    with pytest.raises(FormatError, match="criterion.order: must be null for jensen"):
        check(data)
    assert [c.name for c in criteria_for("time-varying")] == [
        "tv-jensen", "tv-wirtinger", "tv-wirtinger-split"]


def test_a_criterion_that_does_not_apply_to_the_model_is_not_proven():
    """The coupled criterion on delays without a small common divisor: its builder refuses
    (ValueError), and the checker says which criterion could not be built."""
    data = _rehash(certs.corpus(EXAMPLES)["several"])
    data["criterion"] = {"method": "coupled-bessel-legendre", "order": 1, "rate": None}
    data["model"]["delays"][1]["tau"] = "1000003/1000000"
    data = _rehash(data)
    result = check(data)
    assert not result.proven
    assert any("criterion: the delays are not commensurate" in what and not ok
               for what, ok in result.checks), result.checks
