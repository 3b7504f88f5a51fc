"""The one checking core: tolerances, equivalence, verdicts, the answer-key check.

May import: ``kinsolve.derivation``, ``kinsolve.model``, ``kinsolve.symbolic``, ``kinsolve.errors``.
"""
