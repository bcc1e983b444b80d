"""certify's default table on every shipped example, against the default before the anytime
escalation: what each certifies and how long the command takes.

The baseline is the commit before ``certify --budget`` existed (`BASELINE`, checked out with
``git worktree`` into a temporary directory and run from its source); the current one is this
checkout. For every YAML file under examples/ (symbolic ones with the values of
`examples_table.VALUES`) both run ``python -m delaystab certify FILE --json -q`` in a fresh
process, one after the other, ``--repeat`` times (the median wall time is kept). Printed per
file: the best certified delay margin of each (the largest upper end of a verified
certificate that covers [0, h] or every delay: crossing-set, delay-independent and range
rows; "inf" for every delay; "-" for none, and for a robust file, whose table has no such
row), the wall seconds of each, their ratio, and whether the current default certifies at
least the baseline's (within 1e-9 relative). The summary line counts the files where it
certifies less and the total wall time of each over the files the baseline reads (a file of
a newer grammar, which the baseline refuses with exit 2, is left out of the totals).

Run:  python benchmarks/anytime_examples.py [--baseline COMMIT] [--repeat 1] [FILE ...]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from examples_table import VALUES  # noqa: E402

#: the last commit before the anytime table (``certify --budget``)
BASELINE = "6d747ee"


def certify(source: Path, path: Path) -> tuple[float, dict | None, int]:
    """(wall seconds, JSON or None, exit code) of ``certify PATH --json -q`` with the package
    imported from ``source``."""
    env = dict(os.environ, PYTHONPATH=str(source))
    args = [sys.executable, "-m", "delaystab", "certify", str(path), *VALUES.get(path.name, []),
            "--json", "-q"]
    t0 = time.perf_counter()
    out = subprocess.run(args, cwd=source, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    try:
        return wall, json.loads(out.stdout), out.returncode
    except json.JSONDecodeError:
        return wall, None, out.returncode


def best_margin(data: dict | None) -> float | None:
    """The largest upper end of a verified certificate covering [0, h] (or every delay,
    math.inf); None when nothing of the kind is certified."""
    if data is None:
        return None
    best = None
    for c in data.get("certificates", []):
        lo, hi = (c.get("interval") or [None, None])[:2]
        if not c.get("verified") or c.get("decay") is not None or lo != 0 or \
                c.get("kind") not in ("range", "delay-independent") or \
                not c.get("applies_to_file", True):
            continue
        hi = math.inf if hi is None else hi
        best = hi if best is None else max(best, hi)
    return best


def at_least(new, old) -> bool:
    if old is None:
        return True
    return new is not None and (new >= old or math.isclose(new, old, rel_tol=1e-9))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", type=Path)
    ap.add_argument("--baseline", default=BASELINE)
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args(argv)
    files = args.files or sorted((ROOT / "examples").rglob("*.yaml"))
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp) / "baseline"
        subprocess.run(["git", "worktree", "add", "-q", "--detach", str(base), args.baseline],
                       cwd=ROOT, check=True)
        try:
            rows, worse, skipped, totals = [], 0, 0, [0.0, 0.0]
            print(f"baseline {args.baseline} vs this checkout; best certified margin [s], "
                  f"wall [s] (median of {args.repeat})")
            print(f"{'file':38s} {'baseline':>12s} {'now':>12s} {'base s':>8s} {'now s':>8s} "
                  f"{'ratio':>6s}  at least")
            for path in files:
                path = path.resolve()
                rel = path.relative_to(ROOT)
                runs = {"base": [], "now": []}
                found = {}
                for _ in range(args.repeat):
                    for key, source, target in (("base", base, base / rel), ("now", ROOT, path)):
                        wall, data, code = certify(source, target)
                        runs[key].append(wall)
                        found[key] = (best_margin(data), code)
                b, n = (statistics.median(runs[k]) for k in ("base", "now"))
                unread = found["base"][1] == 2        # a grammar the baseline did not have
                if unread:
                    skipped += 1
                else:
                    totals[0] += b
                    totals[1] += n
                ok = at_least(found["now"][0], found["base"][0])
                worse += not ok
                fmt = (lambda x: "-" if x is None else f"{x:.8g}")
                print(f"{str(rel):38s} {fmt(found['base'][0]):>12s} {fmt(found['now'][0]):>12s} "
                      f"{b:8.2f} {n:8.2f} {n / b:6.2f}  {'yes' if ok else 'NO'}"
                      f"{' (the baseline cannot read it: exit 2)' if unread else ''}", flush=True)
                rows.append((rel, ok))
            print(f"{len(rows)} files: the current default certifies less on {worse}; total "
                  f"wall of the {len(rows) - skipped} files both read {totals[0]:.1f} s "
                  f"(baseline) vs {totals[1]:.1f} s (now), ratio {totals[1] / totals[0]:.2f}")
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(base)], cwd=ROOT)
    return 1 if worse else 0


if __name__ == "__main__":
    sys.exit(main())
