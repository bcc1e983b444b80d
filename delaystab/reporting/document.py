"""The report as a document: `report` builds the content (`delaystab.reporting.content.build`),
renders it as one self-contained HTML page and writes it (and a PDF) where asked; what
``delaystab report`` runs and what ``delaystab.report`` calls."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from ..errors import SpecError

from .content import build
from .data import ReportData
from .html import render
from .pdf import write_pdf

__all__ = ["report"]


def report(source, out=None, *, pdf=None, paper: str = "a4", quick: bool = False,
           thorough: bool = False, values: dict | None = None, sweeps=(), designs=(),
           progress=None, command: str | None = None) -> ReportData:
    """Run every stage on the network file ``source`` (`build`), render the HTML and write
    it to ``out`` (and a PDF to ``pdf``, on ``paper`` ``a4`` or ``letter``) when given.
    Returns the `ReportData` with ``html`` set (the page, also when nothing is written).
    The other parameters are `build`'s. A path that is not .html/.htm (``out``) or .pdf
    (``pdf``) is refused before any work (`SpecError`; keys are the command line's option
    names, as in `delaystab.certify`)."""
    if out is not None and not str(out).lower().endswith((".html", ".htm")):
        raise SpecError(f"the report is HTML: give a .html path, got {str(out)!r}", key="-o")
    if pdf is not None and not str(pdf).lower().endswith(".pdf"):
        raise SpecError(f"give a .pdf path, got {str(pdf)!r}", key="--pdf")
    data = build(source, values=values, quick=quick, progress=progress, command=command,
                 thorough=thorough, sweeps=sweeps, designs=designs)
    data = replace(data, html=render(data), out=None if out is None else str(out),
                   pdf=None if pdf is None else str(pdf))
    if out is not None:
        Path(out).write_text(data.html, encoding="utf-8")
    if pdf is not None:
        write_pdf(data.html, pdf, paper=paper)
    return data
