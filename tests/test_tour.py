"""The README's tour, verbatim: every command between the markers ``<!-- tour`` and
``<!-- /tour -->`` runs through the installed console script ``delaystab`` from a temporary
directory holding a copy of ``examples/`` (nothing of the checkout on the path), in order,
and must give the exit code written after it (``# exit N``) and write every file it names with
``--out``, ``--plot`` or ``-o``, non-empty."""

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import EXAMPLES, FROM_SOURCE, ROOT

OUTPUT_OPTIONS = ("--out", "--plot", "-o")


def tour_commands(readme: Path = ROOT / "README.md"):
    """[(command, expected exit code)] of the README's tour block."""
    text = readme.read_text(encoding="utf-8")
    start = text.index("<!-- tour")
    block = text[start:text.index("<!-- /tour -->", start)]
    body = block.split("```sh\n", 1)[1].split("```", 1)[0]
    out = []
    for line in body.splitlines():
        if not line.strip():
            continue
        match = re.fullmatch(r"(delaystab\s.*?)\s+# exit (\d+)\b.*", line)
        assert match, f"README tour line without '# exit N': {line!r}"
        out.append((match.group(1), int(match.group(2))))
    return out


def _console_script():
    """The installed ``delaystab`` beside this Python (the tests' virtual environment)."""
    script = shutil.which("delaystab", path=str(Path(sys.executable).parent))
    if script:
        return [script], {}
    if FROM_SOURCE:          # DELAYSTAB_TEST_SOURCE=1 without an install: the source tree
        return [sys.executable, "-m", "delaystab"], {"PYTHONPATH": str(ROOT)}
    pytest.fail(f"no console script 'delaystab' next to {sys.executable}: is the package installed?")


def test_tour_block_covers_every_command():
    names = [shlex.split(c)[1] for c, _ in tour_commands()]
    for name in ("derive", "exact", "certify", "verify", "simulate", "validate", "sweep",
                 "proofs", "report"):
        assert name in names, f"the README's tour has no 'delaystab {name}'"


def test_readme_tour(tmp_path):
    shutil.copytree(EXAMPLES, tmp_path / "examples")
    prefix, extra_env = _console_script()
    env = {**os.environ, **extra_env}
    for command, expected in tour_commands():
        argv = shlex.split(command)
        run = subprocess.run(prefix + argv[1:], cwd=tmp_path, env=env, capture_output=True,
                             text=True, timeout=900)
        assert run.returncode == expected, (
            f"{command}: exit code {run.returncode}, the README says {expected}\n"
            f"stderr: {run.stderr[-2000:]}\nstdout: {run.stdout[-2000:]}")
        for option, value in zip(argv, argv[1:]):
            if option in OUTPUT_OPTIONS:
                written = tmp_path / value
                assert written.is_file() and written.stat().st_size > 0, \
                    f"{command}: {value} was not written"
