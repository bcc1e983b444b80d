"""Jupyter renderings (_repr_html_ / _repr_latex_) of the derived DDE, the exact analysis,
the certify report and a certificate."""

from html.parser import HTMLParser

from delaystab import derive
from delaystab.exact_analysis import exact
from delaystab.lmi import certify

from conftest import EXAMPLES

GU = EXAMPLES / "benchmarks" / "gu_p192.yaml"


class _Cells(HTMLParser):
    def __init__(self):
        super().__init__()
        self.rows, self.cells, self.text = 0, [], []

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self.rows += 1

    def handle_data(self, data):
        self.text.append(data)


def _parse(html):
    p = _Cells()
    p.feed(html)
    return p.rows, "".join(p.text)


def test_derived_dde_latex():
    latex = derive(GU)._repr_latex_()
    assert latex.startswith("$$") and latex.endswith("$$") and r"\begin{aligned}" in latex


def test_exact_html():
    rows, text = _parse(exact(derive(GU).numeric())._repr_html_())
    assert "stable for delays below 6.17258137" in text
    assert "6.172581371" in text
    assert rows >= 5


def test_certify_report_and_certificate_html():
    report = certify(derive(GU), methods=[("wirtinger", None)])
    rows, text = _parse(report._repr_html_())
    assert rows == 1 + len(report.table())
    assert "certified" in text and "6.0593" in text
    cert = next(r.certificate for r in report.rows if r.certificate is not None)
    rows, text = _parse(cert._repr_html_())
    assert cert.claim() in text and "yes" in text
