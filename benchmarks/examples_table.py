"""What `delaystab certify` says about every example: the table of examples/README.md.

For every YAML file under examples/ (symbolic ones with the values in VALUES) runs
``delaystab certify FILE --json`` and ``delaystab exact FILE --json`` in a fresh process and
writes one Markdown row per file: states, the exact stable set (delay margin), the best
certified delay with its criterion, the verdict at the nominal delay and certify's exit
code. The table replaces what is between the markers ``<!-- examples-table -->`` and
``<!-- /examples-table -->`` in examples/README.md (``--check`` only prints it).
`tests/test_examples_readme.py` checks that the table lists exactly the files in examples/.

Run:  python benchmarks/examples_table.py [--check] [FILE ...]
      (every file: 2 min 16 s on 2 cores on 2026-12-18, the self-delayed ring's certify
      table 42 s of it; with FILEs only those rows are run again)
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
README = EXAMPLES / "README.md"
BEGIN, END = "<!-- examples-table -->", "<!-- /examples-table -->"

#: Parameter values for files with declared parameters (as the README's commands give them).
VALUES = {"symbolic_ring.yaml": ["--set", "a=2,h=0.4"]}

HEADER = ("| file | states | exact stable set [s] | best certified delay [s] (criterion) "
          "| verdict at the nominal delay | exit |\n|---|---:|---|---|---|---:|")


def run(command: str, path: Path) -> tuple[dict | None, int, str]:
    """``delaystab COMMAND FILE --json -q`` in a fresh process: (JSON, exit code, stderr)."""
    args = [sys.executable, "-m", "delaystab", command, str(path.relative_to(ROOT)),
            *VALUES.get(path.name, []), "--json", "-q"]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
    out = subprocess.run(args, cwd=ROOT, env=env, capture_output=True, text=True)
    try:
        data = json.loads(out.stdout)
    except json.JSONDecodeError:
        data = None
    return data, out.returncode, out.stderr.strip()


CACHE = Path(os.environ.get("DELAYSTAB_CACHE_DIR", Path.home() / ".cache" / "delaystab")) \
    / "examples_table.json"


def cached(command: str, path: Path) -> tuple[dict | None, int, str]:
    """`run`, or its result from an earlier run on the same file content (the cache is
    keyed by command, the file's SHA-256, the arguments and delaystab's source; remove
    it to run everything again)."""
    import hashlib
    code_hash = hashlib.sha256()
    for source in sorted((ROOT / "delaystab").rglob("*.py")):
        code_hash.update(source.read_bytes())
    key = " ".join([command, hashlib.sha256(path.read_bytes()).hexdigest(),
                    *VALUES.get(path.name, []), code_hash.hexdigest()[:16]])
    try:
        store = json.loads(CACHE.read_text())
    except (OSError, ValueError):
        store = {}
    if key in store:
        return tuple(store[key])
    result = run(command, path)
    store[key] = list(result)
    CACHE.parent.mkdir(parents=True, exist_ok=True)
    CACHE.write_text(json.dumps(store))
    return result


def _num(x) -> str:
    return "inf" if x is None or (isinstance(x, float) and math.isinf(x)) else f"{x:.6g}"


def stable_set(exact: dict | None) -> str:
    """The exact stable set of constant delays, as intervals."""
    if exact is None:
        return "-"
    if exact.get("kind") == "switching":       # each mode alone
        return "each mode alone: " + "; ".join(f"mode {k} {stable_set(m)}"
                                               for k, m in enumerate(exact["modes"]))
    if exact.get("delay_independent"):
        return "every constant delay"
    parts = exact.get("stable_intervals") or []
    if not parts:
        return "none"
    return " U ".join(f"({_num(lo)}, {_num(hi)})" if lo > 0 else f"[0, {_num(hi)})"
                      for lo, hi in parts)


NAMES = {"delay-independent": "delay-independent LMI", "jensen": "Jensen",
         "wirtinger": "Wirtinger", "bessel-legendre": "Bessel-Legendre",
         "coupled-bessel-legendre": "coupled Bessel-Legendre",
         "consensus-explicit": "explicit LaSalle certificate", "tv-jensen": "Jensen + RCC",
         "tv-wirtinger": "Wirtinger + RCC", "tv-wirtinger-split": "Wirtinger + RCC, split"}


def criterion(c: dict) -> str:
    name = NAMES.get(c["method"], c["method"])
    if c.get("order") is not None and c["method"] in ("bessel-legendre", "coupled-bessel-legendre"):
        name += f" N={c['order']}"
    if c["kind"] == "time-varying":
        bound = "unknown rate" if c.get("rate") is None else (
            f"|tau'| <= {c['rate']:g}" if "split" in c["method"] else f"tau' <= {c['rate']:g}")
        return f"{name}, {bound}"
    return f"{name}, {c['kind']}" if c["kind"] in ("range", "point") else name


#: Which claim a row makes, in the order the table prefers them: every constant delay, the
#: delay margin (range [0, h] or [h1, h2]), a time-varying delay, one delay.
PREFERENCE = ("delay-independent", "range", "time-varying", "point")


def best(cert: dict | None, tau_max: float | None) -> str:
    """The strongest delay claim certified: the claims of the most preferred kind (see
    `PREFERENCE`; time-varying first when the file's delay is time-varying), the largest of
    them (decay-rate rows left out: they claim something else)."""
    if cert is None:
        return "-"
    if "box_certified" in cert:                # certify --robust: one functional over a box
        if cert["certified_margin"] is None:
            return "nothing certified" if cert["factor"] is None else \
                "every constant delay over the box"
        return (f"[0, {cert['certified_margin']:.8g}] over the box ({cert['functional']}, "
                f"{cert['vertices']} vertex blocks)")
    if cert.get("switching"):                  # the common functional's rows
        done = [r for r in cert["rows"] if r["tau_certified"] is not None]
        if not done:
            return "nothing certified"
        top = max(done, key=lambda r: r["tau_certified"])
        name = NAMES[top["method"]] + (f" N={top['order']}" if top["order"] is not None else "")
        return (f"[0, {top['tau_certified']:.8g}] for arbitrary switching ({name}, common "
                "functional)")
    rows = [c for c in cert["certificates"] if c["verified"] and c.get("decay") is None]
    if not rows:
        return "nothing certified"
    order = list(PREFERENCE)
    if any(c["kind"] == "time-varying" for c in cert["certificates"]):
        order.remove("time-varying")
        order.insert(0, "time-varying")
    kind = next(k for k in order if any(c["kind"] == k for c in rows))
    rows = [c for c in rows if c["kind"] == kind]
    if kind == "delay-independent":
        return f"every constant delay ({criterion(rows[0])})"
    top = max(rows, key=lambda c: c["interval"][1])   # the first (lowest) criterion on a tie
    lo, hi = top["interval"]
    capped = tau_max is not None and hi >= tau_max * (1 - 1e-9)
    h = f"{hi:.8g}" + (" (the search cap)" if capped else "")
    if kind == "point":
        where = f"the point {h}"
    elif kind == "time-varying":
        where = f"tau(t) in [{lo:g}, {h}]"
    else:
        where = f"[{lo:.8g}, {h}]" if lo > 0 else f"[0, {h}]"
    return f"{where} ({criterion(top)})"


def verdict(cert: dict | None, code: int, err: str) -> str:
    if cert is None:
        return f"error: {err.splitlines()[-1] if err else 'no output'}"
    if "box_certified" in cert:
        return "the file's box certified" if cert["box_certified"] else \
            "the file's box NOT certified"
    tau = _num(cert["nominal_tau"])
    if cert.get("switching"):
        return (f"{tau} s certified for arbitrary switching" if cert["ok"] else
                f"{tau} s NOT certified for arbitrary switching (the file's header says why)")
    if cert["nominal_certified"]:
        return f"{tau} s certified"
    return f"{tau} s NOT certified (the file's header says why)"


def existing_rows() -> dict[str, str]:
    """The rows of the table now in examples/README.md, by file."""
    text = README.read_text(encoding="utf-8")
    table = text.partition(BEGIN)[2].partition(END)[0]
    rows = [line for line in table.splitlines() if line.startswith("| [")]
    return {row[3:row.index("]")]: row for row in rows}


def table(only=None) -> str:
    """The Markdown table; with ``only`` (paths relative to examples/) just those files are
    run again and the other rows are kept from examples/README.md (files no longer present
    are dropped, new ones run). Results come from `cached`."""
    kept = existing_rows() if only else {}
    rows = []
    for path in sorted(EXAMPLES.rglob("*.yaml")):
        rel = path.relative_to(EXAMPLES).as_posix()
        if only and rel not in only and rel in kept:
            rows.append(kept[rel])
            continue
        start = time.perf_counter()
        cert, code, err = cached("certify", path)
        exact, _, _ = cached("exact", path)
        print(f"{rel}: exit {code}, {time.perf_counter() - start:.0f} s", file=sys.stderr)
        states = (exact["modes"][0]["states"] if exact.get("kind") == "switching"
                  else exact["states"]) if exact else "-"
        extra = f" (`{' '.join(VALUES[path.name])}`)" if path.name in VALUES else ""
        rows.append(f"| [{rel}]({rel}){extra} | {states} | {stable_set(exact)} | "
                    f"{best(cert, exact and exact.get('tau_max'))} | "
                    f"{verdict(cert, code, err)} | {code} |")
    return HEADER + "\n" + "\n".join(rows)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    only = {Path(a).resolve().relative_to(EXAMPLES).as_posix() for a in argv
            if not a.startswith("--")}
    text = table(only)
    if "--check" in argv:
        print(text)
        return 0
    readme = README.read_text(encoding="utf-8")
    head, sep, rest = readme.partition(BEGIN)
    _, sep2, tail = rest.partition(END)
    if not sep or not sep2:
        raise SystemExit(f"{README}: markers {BEGIN} ... {END} not found")
    stamp = time.strftime("%Y-%m-%d", time.gmtime())
    README.write_text(f"{head}{BEGIN}\n<!-- written by benchmarks/examples_table.py on {stamp};"
                      f" do not edit by hand -->\n{text}\n{END}{tail}", encoding="utf-8")
    print(f"wrote {README.relative_to(ROOT)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
