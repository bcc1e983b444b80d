"""The resource limits on everything a user (or a stranger) hands delaystab: one place.

Network files and options come from people delaystab does not know, so every input path is
bounded before the work that its size would cost: a file larger than `MAX_FILE_BYTES`, a
YAML document whose nodes (aliases expanded) outnumber `MAX_YAML_NODES` or nest deeper
than `MAX_YAML_DEPTH`, an expression longer than `MAX_EXPRESSION_CHARS`, with more than
`MAX_EXPRESSION_NODES` syntax nodes, nested deeper than `MAX_EXPRESSION_DEPTH`, or whose
exact value could need more than `MAX_DIGITS` decimal digits (``9**9**9**9``) is refused
with one line naming the key and the limit (a `SpecError`, exit code 2), before PyYAML or
sympy spends the time.

The sizes of the model are capped where its matrices are built: a network of more than
`MAX_STATES` states (dof x agents; a raw system's size), more than `MAX_DOF` joints per
agent, or more than `MAX_MATRIX_ENTRIES` entries in its matrices A, B_1..B_K together
((K + 1) N^2) is refused at load. The caps are what the 2-core, 24 GB machine handles: the
ring of 1,000 one-DOF agents of ``benchmarks/scale.py`` derives in about 25 s and certifies
in about 4 min with 5.5 GB; 2,000 states derive in about 150 s; dense sympy matrices of 16
million entries take about 2 GB.

Numbers must be representable in double precision without losing their meaning: a value's
magnitude at most `MAX_MAGNITUDE`, a nonzero value at least `MIN_MAGNITUDE` in magnitude
(smaller ones would be read as 0 or a denormal by every numeric step); a positive delay at
least `DELAY_RESOLUTION` seconds (a delay typed 1e-400 is not silently 0: it is refused;
write 0 for no delay) and at most `MAX_DELAY`. The numeric options of the command line are
bounded as well (`delaystab.cli.common.number`): finite, of the right sign, and within
`MAX_TAU_MAX`, `MAX_DECAY`, `MAX_BUDGET`, `MAX_COUNT` where those apply.

Every limit is a module constant; the ones a user may need to raise (the size limits) can
be raised by the environment variable ``DELAYSTAB_LIMIT_<NAME>`` (e.g.
``DELAYSTAB_LIMIT_MAX_STATES=4000``), which the error message names. The numeric
representability bounds are not configurable.
"""

from __future__ import annotations

import os


def _configurable(name: str, default: int) -> int:
    text = os.environ.get(f"DELAYSTAB_LIMIT_{name}")
    if text is None:
        return default
    try:
        value = int(text)
    except ValueError:
        return default
    return value if value > 0 else default


#: bytes of one network file (a 1,000-agent ring file is about 50 KB)
MAX_FILE_BYTES = _configurable("MAX_FILE_BYTES", 8 * 1024 * 1024)
#: YAML nodes of one document, every alias counted as the nodes it stands for
MAX_YAML_NODES = _configurable("MAX_YAML_NODES", 2_000_000)
#: nesting of YAML mappings and sequences (a network file needs 6)
MAX_YAML_DEPTH = _configurable("MAX_YAML_DEPTH", 64)
#: characters of one YAML scalar (a number's text, a name, an expression)
MAX_SCALAR_CHARS = _configurable("MAX_SCALAR_CHARS", 100_000)

#: characters of one expression (a weight, an entry, a --set value)
MAX_EXPRESSION_CHARS = _configurable("MAX_EXPRESSION_CHARS", 10_000)
#: syntax nodes of one expression
MAX_EXPRESSION_NODES = _configurable("MAX_EXPRESSION_NODES", 2_000)
#: nesting of one expression's syntax tree (a chain a + b + c counts as one level)
MAX_EXPRESSION_DEPTH = _configurable("MAX_EXPRESSION_DEPTH", 100)
#: decimal digits of a number typed, and bound on the digits an expression's exact value
#: (numerators and denominators) may need; an integer power of a parameter is bounded by
#: MAX_EXPONENT
MAX_DIGITS = _configurable("MAX_DIGITS", 1_000)
#: largest |n| of a power x**n whose base is not a number (a parameter)
MAX_EXPONENT = _configurable("MAX_EXPONENT", 1_000)

#: joints per agent
MAX_DOF = _configurable("MAX_DOF", 100)
#: states of the error DDE: dof x agents for a network, the size of system.A for a raw DDE
MAX_STATES = _configurable("MAX_STATES", 2_000)
#: entries of the matrices A, B_1..B_K together, (K + 1) N^2
MAX_MATRIX_ENTRIES = _configurable("MAX_MATRIX_ENTRIES", 16_000_000)

#: largest magnitude of a number (an entry, a weight, a gain, a rate, a --set value)
MAX_MAGNITUDE = 1e15
#: smallest magnitude of a nonzero number
MIN_MAGNITUDE = 1e-100
#: smallest positive delay [s]
DELAY_RESOLUTION = 1e-12
#: largest delay [s] (of a file, --tau; the exact analysis overflows near 1e6 s)
MAX_DELAY = 1e4
#: largest end of the delay range examined (--tau-max) [s]
MAX_TAU_MAX = 10 * MAX_DELAY
#: largest decay rate asked for (--decay) [1/s]
MAX_DECAY = 1e3
#: largest time budget of certify's default table (--budget) [s]: a week
MAX_BUDGET = 7 * 86400.0
#: most rightmost roots asked for (--roots), points of a range (--gain-range, --sweep-tau)
MAX_COUNT = 10_000
#: longest simulated time (--t-end, and its steps) [s]
MAX_T_END = 1e6
#: most points of a sweep (--samples, --chunk)
MAX_SAMPLES = 10_000_000
#: points of one sweep (a grid's product of counts, times the draws)
MAX_POINTS = 1_000_000
#: uncertain parameters of one file (delay ranges, weight intervals, measurement errors):
#: its box has 2^m vertices, each one analysed (and, certified, one LMI block each)
MAX_UNCERTAIN_PARAMETERS = _configurable("MAX_UNCERTAIN_PARAMETERS", 12)


def over(name: str, what: str) -> str:
    """``what`` (e.g. "2500 states") and the limit ``name`` it is over, saying how to raise
    it: "2500 states (over the limit MAX_STATES = 2000; raise it with the environment
    variable DELAYSTAB_LIMIT_MAX_STATES)"."""
    return (f"{what} (over the limit {name} = {globals()[name]}; raise it with the "
            f"environment variable DELAYSTAB_LIMIT_{name})")
