"""Solvers: pure functions from a validated model to a :class:`~kinsolve.derivation.Derivation`.

One module per routine; none prints or touches a file.
"""
