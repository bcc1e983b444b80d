"""Solver-free proofs that a certificate's matrix inequalities hold: the definiteness proof
lives in the trusted kernel (`delaystab.kernel.program`); re-exported here for the search."""

from ..kernel.program import check_blocks, positive_definite

__all__ = ["check_blocks", "positive_definite"]
