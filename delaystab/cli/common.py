"""What every command shares: exit codes, ``--set`` values, loading a file, the progress bar
and printing a result in the format asked for (`delaystab.cli.parents`: its ``to_text()``,
`delaystab.jsonio.dumps` of its ``to_json()``, or its ``to_table()`` as CSV, LaTeX or
markdown).

Exit codes: 0 success (or a positive verdict), 1 a negative verdict, 2 bad input (one line
on standard error: ``FILE: key.path: what is wrong``), 3 an internal or solver failure.
"""

from __future__ import annotations

import argparse
import re
import sys
from fractions import Fraction

from .. import limits

EXIT_OK, EXIT_NEGATIVE, EXIT_INPUT, EXIT_FAILURE = 0, 1, 2, 3

_DECIMAL = re.compile(r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?([0-9]+))?"
                      r"(?:/[0-9]+)?$")


def number(*, low=None, high=None, above=None, integer=False, exact=False, delay=False):
    """The ``type=`` of a bounded numeric option: the text read exactly (a decimal or p/q,
    never through a float), refused with one line (argparse's ``argument --X: ...``, exit 2)
    unless finite and within the bounds.

    ``low``/``high``: inclusive bounds; ``above``: an exclusive lower bound; ``integer``: an
    int; ``exact``: the value as a `Fraction` (an option that binds the exact model), else a
    float; ``delay``: a delay [s], 0 or between `limits.DELAY_RESOLUTION` and
    `limits.MAX_DELAY`. Any other nonzero value is at least `limits.MIN_MAGNITUDE` and at
    most `limits.MAX_MAGNITUDE` in magnitude.
    """
    if delay:
        high = limits.MAX_DELAY if high is None else min(high, limits.MAX_DELAY)

    def parse(text: str):
        t = text.strip()
        if integer:
            if not re.fullmatch(r"[-+]?[0-9]{1,18}", t):
                raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}")
            value = int(t)
        else:
            m = _DECIMAL.match(t)
            if not m or len(t) > 100 or (m.group(1) and len(m.group(1)) > 4):
                raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
            try:
                value = Fraction(t)
            except (ValueError, ZeroDivisionError):
                raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        if low is not None and value < low or high is not None and value > high or \
                above is not None and value <= above:
            raise argparse.ArgumentTypeError(f"{t} is out of range: expected "
                                             + _range(low, high, above))
        if not integer and value != 0:
            if abs(value) > limits.MAX_MAGNITUDE:
                raise argparse.ArgumentTypeError(
                    f"{t} is too large (at most {limits.MAX_MAGNITUDE:g} in magnitude)")
            smallest = limits.DELAY_RESOLUTION if delay else limits.MIN_MAGNITUDE
            if abs(value) < smallest:
                raise argparse.ArgumentTypeError(
                    f"{t} is below the resolution {smallest:g}" + (" s (write 0 for no delay)"
                                                                   if delay else ""))
        return value if integer or exact else float(value)
    parse.__name__ = "integer" if integer else "number"
    return parse


def number_range(text: str, key: str, *, delay=False, count=None, form="START:STOP:COUNT"):
    """``START:STOP[:COUNT]`` -> (start, stop, count), each checked as `number` checks an
    option (``delay``: both ends delays; ``count``: the default COUNT, None: COUNT required),
    START <= STOP and 1 <= COUNT <= `limits.MAX_COUNT`; else a `SpecError` naming ``key``."""
    from ..errors import SpecError
    parts = text.split(":")
    if len(parts) not in ((2, 3) if count is not None else (3,)):
        raise SpecError(f"expected {form}, got {text!r}", key=key)
    end = number(low=0, delay=True) if delay else number()
    try:
        start, stop = end(parts[0]), end(parts[1])
        n = number(low=1, high=limits.MAX_COUNT, integer=True)(parts[2]) if len(parts) > 2 \
            else count
    except argparse.ArgumentTypeError as err:
        raise SpecError(f"{err} in {text!r} ({form})", key=key) from None
    if stop < start:
        raise SpecError(f"expected START <= STOP, got {text!r}", key=key)
    return start, stop, n


def _range(low, high, above) -> str:
    def show(v):
        return f"{v:g}" if isinstance(v, float) else str(v)
    parts = []
    if above is not None:
        parts.append(f"> {show(above)}")
    if low is not None:
        parts.append(f">= {show(low)}")
    if high is not None:
        parts.append(f"<= {show(high)}")
    return " and ".join(parts)


def values(assignments: list[str] | None) -> dict:
    """``--set a=2,h=0.4 --set b=1`` -> {"a": 2, "h": 0.4, "b": 1}."""
    from ..model.expression import parse_assignment      # sympy: imported by the commands, not --help

    out = {}
    for item in assignments or []:
        for part in item.split(","):
            if part.strip():
                name, value = parse_assignment(part)
                out[name] = value
    return out


def warn(spec) -> None:
    """Print the file's warnings on standard error, each once."""
    for w in dict.fromkeys(spec.warnings):
        print(f"warning: {w}", file=sys.stderr)


def load(args):
    """The file of ``args`` read (its warnings printed): the `Network` or `RawSystem`."""
    from ..spec.network_file import load as load_spec

    spec = load_spec(args.file)
    warn(spec)
    return spec


def load_numeric(args, spec=None):
    """File (or its ``spec``, already loaded) -> (spec, ErrorDDE, LinearDDE), printing the
    spec's warnings when it reads the file."""
    from ..symbolic.error_dde import derive

    spec = load(args) if spec is None else spec
    dde = derive(spec, values(args.set))
    return spec, dde, dde.numeric()


def emit(result, args, *, table: str | None = None, **text_options) -> None:
    """Print ``result`` in the format of ``args`` (`delaystab.cli.parents`): its JSON, its
    text, or its table (``result.to_table()``, or ``result.to_table(table)``: one of
    several) in that table format."""
    form = getattr(args, "format", "text")
    if form == "json":
        from ..jsonio import dumps
        print(dumps(result.to_json()))
    elif form == "text":
        print(result.to_text(**text_options))
    else:
        print_table(result.to_table() if table is None else result.to_table(table), form)


def print_table(table, form: str) -> None:
    """Print a `delaystab.presentation.tables.Table` as ``form`` (csv, latex, markdown)."""
    text = table.write(form)
    sys.stdout.write(text if text.endswith("\n") else text + "\n")


def is_json(args) -> bool:
    """Whether ``args`` asks for JSON (``--json`` or ``--format json``)."""
    return getattr(args, "format", "text") == "json"


def is_text(args) -> bool:
    """Whether ``args`` asks for the text (no --format, or ``--format text``)."""
    return getattr(args, "format", "text") == "text"


def refuse_table(args, why: str) -> None:
    """A table format asked for where the result has no table: one line naming --format."""
    if getattr(args, "format", "text") not in ("text", "json"):
        from ..errors import SpecError
        raise SpecError(f"{args.format} needs a table, and {why}: use --format text or json",
                        key="--format")


def print_json(data) -> None:
    """Print plain data through the package's one encoder."""
    from ..jsonio import dumps
    print(dumps(data))


class Progress:
    """A one-line progress bar on standard error: called with the fraction done, or with
    (stage, fraction done)."""

    def __init__(self, label: str):
        self.label = label
        self.shown = False

    def __call__(self, *args) -> None:
        *stage, fraction = args
        text = self.label + (f": {stage[0]}" if stage else "")
        width = 30
        done = int(round(width * min(max(fraction, 0.0), 1.0)))
        sys.stderr.write(f"\r{text[:72]:<72} [{'#' * done}{'.' * (width - done)}] "
                         f"{100 * fraction:5.1f}%")
        sys.stderr.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


def progress(args, label: str):
    """A progress bar when standard error is a terminal and --quiet is not given."""
    return Progress(label) if sys.stderr.isatty() and not args.quiet else None


def closing(bar) -> None:
    if bar is not None:
        bar.close()
