"""Every result's ``ok`` is derived from its typed ``status`` (`delaystab.status`), its JSON
states both, and the command exits with the status's code."""

import json

import numpy as np
import pytest

import delaystab
from delaystab.cli import main
from delaystab.model.dde import LinearDDE
from delaystab.status import (BindingStatus, CertifyStatus, ExactStatus, Status,
                              ValidationStatus)

from conftest import EXAMPLES


def test_a_status_is_a_word_and_an_exit_code():
    assert ExactStatus.STABLE.ok and ExactStatus.STABLE.code == 0
    assert not ExactStatus.NOT_STABLE.ok and ExactStatus.NOT_STABLE.code == 1
    assert CertifyStatus.of(False) is CertifyStatus.NOT_CERTIFIED
    assert CertifyStatus.of(False, CertifyStatus.NOT_CERTIFIABLE).code == 1
    assert ValidationStatus("do not agree") is ValidationStatus.DISAGREE
    assert str(BindingStatus.OTHER_SYSTEM) == "another system"
    for kind in Status.__subclasses__():          # one success member in each, first
        members = list(kind)
        assert members[0].ok and [m.ok for m in members].count(True) == 1, kind


@pytest.mark.parametrize("a, expected", [(-1.0, ExactStatus.STABLE),
                                         (0.5, ExactStatus.NOT_STABLE)])
def test_exact_status_behind_ok(a, expected):
    """x' = a x - 0.2 x(t - 1): stable for a = -1, unstable for a = 0.5."""
    ex = delaystab.exact(LinearDDE.from_matrices(np.array([[a]]), [(np.array([[-0.2]]), 1.0)]))
    assert ex.status is expected and ex.ok is expected.ok
    data = ex.to_json()
    assert data["status"] == str(expected) and data["ok"] is expected.ok


@pytest.mark.parametrize("command", [["exact"], ["certify", "--method", "jensen"]])
def test_the_command_exits_with_the_status_code(command, capsys):
    path = EXAMPLES / "literature" / "gu_p192.yaml"
    code = main([*command, str(path), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert data["ok"] is (code == 0)
    assert data["status"] in {m.value for kind in Status.__subclasses__() for m in kind}
    assert code == next(m.code for kind in Status.__subclasses__() for m in kind
                        if m.value == data["status"])


def test_the_proofs_checklist_is_a_typed_result(monkeypatch):
    """`delaystab.proofs.run` returns a `Checklist` whose status decides the exit code: an
    error (a bug in a proof) is 3, a failed step 1, else 0."""
    from delaystab import proofs
    from delaystab.status import ProofsStatus
    first, second = (proofs.load(n) for n in proofs.MODULES[:2])
    assert proofs.run([first.ID]).status is ProofsStatus.HOLD
    monkeypatch.setattr(first, "prove", lambda: (_ for _ in ()).throw(
        proofs.ProofFailure("step 2")))
    result = proofs.run([first.ID])
    assert result.status is ProofsStatus.FAILED and not result.ok and len(result) == 1
    assert result.to_json()[0]["verdict"] == "failed" and "1 failed" in result.to_text()
    monkeypatch.setattr(second, "prove", lambda: 1 / 0)
    assert proofs.run([first.ID, second.ID]).status.code == 3
