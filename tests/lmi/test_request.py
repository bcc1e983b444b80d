"""certify's request, resolved in the library (the command only passes its options on)."""

import dataclasses

import pytest

import delaystab
from conftest import EXAMPLES
from delaystab.errors import SpecError
from delaystab.kernel import CRITERIA
from delaystab.lmi.request import method_choices, resolve_methods


def test_a_criterion_gets_its_default_order_and_an_order_only_where_it_has_orders():
    assert resolve_methods(None, None) is None
    assert resolve_methods("jensen", None) == [("jensen", None)]
    bl = CRITERIA["bessel-legendre"]
    assert resolve_methods("bessel-legendre", None) == [("bessel-legendre", bl.default_order)]
    assert resolve_methods("bessel-legendre", max(bl.orders)) == \
        [("bessel-legendre", max(bl.orders))]
    for method, order, key in ((None, 2, "--order"), ("jensen", 2, "--order"),
                               ("bessel-legendre", max(bl.orders) + 1, "--order"),
                               ("no-such", None, "--method")):
        with pytest.raises(SpecError) as err:
            resolve_methods(method, order)
        assert err.value.key == key


def test_the_choices_are_the_registry_criteria_for_constant_delays():
    choices = method_choices()
    assert "jensen" in choices and "bessel-legendre" in choices
    assert all(CRITERIA[m].build is not None for m in choices)


@pytest.mark.parametrize("option, key", [({"kinds": ("point",)}, "--kind"),
                                         ({"rate": 0.5}, "--rate"), ({"decay": 0.3}, "--decay"),
                                         ({"l2": "d"}, "--l2"), ({"sparsity": "agent"}, "--sparsity"),
                                         ({"method": "delay-independent"}, "--method")])
def test_a_switching_request_for_another_claim_is_refused_before_any_solve(option, key):
    path = EXAMPLES / "switching_ring_path.yaml"
    with pytest.raises(SpecError) as err:
        delaystab.certify(path, **option)
    assert err.value.key == key


def test_method_and_methods_together_are_refused():
    with pytest.raises(SpecError, match="not both"):
        delaystab.certify(EXAMPLES / "literature" / "scalar_hayes.yaml", method="jensen",
                          methods=[("wirtinger", None)])


def test_the_report_result_is_frozen_and_prints_what_the_command_prints():
    from delaystab.reporting.data import ReportDraft
    draft = ReportDraft("t", "f.yaml", "c", "Certified: ...", True)
    draft.sections["x"] = {"a": 1}
    data = draft.result()
    with pytest.raises(dataclasses.FrozenInstanceError):
        data.verdict = "other"
    with pytest.raises(TypeError):
        data.sections["y"] = 2
    data = dataclasses.replace(data, html="<p>é</p>", out="r.html")
    assert data.to_json()["bytes"] == len("<p>é</p>".encode()) and data.to_json()["ok"]
    assert data.to_text().splitlines() == ["Certified: ...", "wrote r.html (0 kB)"]


@pytest.mark.parametrize("out, pdf, key", [("r.pdf", None, "-o"), ("r.html", "r.png", "--pdf")])
def test_the_report_refuses_a_wrong_suffix_before_any_work(monkeypatch, out, pdf, key):
    from delaystab.reporting import document
    monkeypatch.setattr(document, "build", lambda *a, **k: pytest.fail("built"))
    with pytest.raises(SpecError) as err:
        document.report(EXAMPLES / "literature" / "scalar_hayes.yaml", out, pdf=pdf)
    assert err.value.key == key
