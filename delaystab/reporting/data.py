"""The report's content as plain data (`ReportData`) and its provenance: where the input
came from, the versions and settings it was computed with."""

from __future__ import annotations

import platform
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from types import MappingProxyType

from ..status import CertifyStatus
from .._version import __version__


@dataclass
class ReportDraft:
    """The report's content while the stages fill it in (`delaystab.reporting.content.build`
    writes into ``sections``, ``figures``, ``verdict``); `result` freezes it."""

    title: str
    file: str
    command: str
    verdict: str
    verdict_ok: bool
    sections: dict = field(default_factory=dict)
    figures: dict = field(default_factory=dict)
    provenance: dict = field(default_factory=dict)
    seconds: dict = field(default_factory=dict)

    def result(self) -> "ReportData":
        return ReportData(self.title, self.file, self.command, self.verdict, self.verdict_ok,
                          MappingProxyType(dict(self.sections)),
                          MappingProxyType(dict(self.figures)),
                          MappingProxyType(dict(self.provenance)),
                          MappingProxyType(dict(self.seconds)))


@dataclass(frozen=True)
class ReportData:
    """The report's content (plain data and rendered fragments), frozen (read-only
    mappings). ``html``: the rendered page; ``out``, ``pdf``: where it was written
    (`delaystab.reporting.report` sets them; `render` computes the page)."""

    title: str
    file: str
    command: str
    verdict: str
    verdict_ok: bool
    sections: Mapping = field(default_factory=lambda: MappingProxyType({}))
    figures: Mapping = field(default_factory=lambda: MappingProxyType({}))
    provenance: Mapping = field(default_factory=lambda: MappingProxyType({}))
    seconds: Mapping = field(default_factory=lambda: MappingProxyType({}))
    html: str | None = field(default=None, repr=False)
    out: str | None = None
    pdf: str | None = None

    @property
    def status(self) -> CertifyStatus:
        """CERTIFIED when the report's verdict is (the nominal delays certified,
        `verdict_ok`), else NOT_CERTIFIED."""
        return CertifyStatus.of(self.verdict_ok)

    @property
    def ok(self) -> bool:
        """``status.ok``: ``delaystab report`` exits 0."""
        return self.status.ok

    @property
    def bytes(self) -> int:
        """The size of the HTML page [bytes] (0 before it is rendered)."""
        return len(self.html.encode()) if self.html else 0

    def to_json(self) -> dict:
        """What ``delaystab report --json`` prints (``verdict_ok`` is ``ok``, kept for
        scripts; `docs/reference/json.md`)."""
        return {"ok": self.ok, "status": str(self.status), "file": self.file, "out": self.out,
                "pdf": self.pdf, "verdict": self.verdict, "verdict_ok": self.verdict_ok,
                "seconds": dict(self.seconds), "bytes": self.bytes}

    def to_text(self) -> str:
        """What ``delaystab report`` prints: the verdict and what was written."""
        lines = [self.verdict]
        if self.out:
            lines.append(f"wrote {self.out} ({self.bytes / 1e3:.0f} kB)"
                         + (f" and {self.pdf}" if self.pdf else ""))
        return "\n".join(lines)

    def __repr__(self) -> str:
        state = "certified" if self.verdict_ok else "NOT certified"
        return (f"ReportData({self.title[:60]!r}, {len(self.sections)} sections, "
                f"{len(self.figures)} figures, {state})")


def _version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "not installed"


def source_provenance(path) -> dict:
    """Where the input file came from: its SHA-256, and the git commit of the repository it
    lies in (``git rev-parse HEAD``; whether the file differs from that commit) when it is in
    a git checkout and git is installed; the commit keys are absent otherwise."""
    import hashlib
    import subprocess
    file = Path(path)
    out = {"file": str(path), "sha256": hashlib.sha256(file.read_bytes()).hexdigest()}
    folder = file.resolve().parent

    def git(*args):
        try:
            done = subprocess.run(["git", "-C", str(folder), *args], capture_output=True,
                                  text=True, timeout=20)
        except (OSError, subprocess.SubprocessError):
            return None
        return done.stdout.strip() if done.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    if commit:
        out["git_commit"] = commit
        status = git("status", "--porcelain", "--", file.resolve().name)
        if status is not None:
            out["git_file_state"] = ("unchanged since that commit" if status == "" else
                                     "modified or untracked (not as committed)")
    return out


def provenance(command, seconds, path=None) -> dict:
    """The report's provenance: the input, versions, platform, solver settings, seconds."""
    from ..lmi.search import AUTO_SCS_ROWS, RTOL, SOLVER_OPTIONS
    return {
        "input": source_provenance(path) if path is not None else {},
        "versions": {"delaystab": __version__, "python": platform.python_version(),
                     **{p: _version(p) for p in ("numpy", "scipy", "sympy", "cvxpy", "clarabel",
                                                 "scs", "python-flint", "control", "numba", "matplotlib")}},
        "platform": platform.platform(),
        "solver_settings": {"clarabel": SOLVER_OPTIONS["clarabel"], "scs": SOLVER_OPTIONS["scs"],
                            "auto: SCS from LMI rows": AUTO_SCS_ROWS, "search relative tolerance": RTOL},
        "seconds": {k: round(v, 2) for k, v in seconds.items()},
        "command": command,
        "generated": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
    }
