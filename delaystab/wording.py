"""Counts in the text the package prints: "1 state", "3 states", "1 agent x 2 joints"."""

from __future__ import annotations

__all__ = ["count"]

_PLURALS = {"delay": "delays", "state": "states", "agent": "agents", "joint": "joints",
            "edge": "edges", "run": "runs", "piece": "pieces", "solve": "solves"}


def count(n: int, noun: str) -> str:
    """``n`` and ``noun``, the noun in the plural unless n is 1 ("1 state", "0 states")."""
    return f"{n} {noun if n == 1 else _PLURALS.get(noun, noun + 's')}"
