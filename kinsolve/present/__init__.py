"""Presenters: the one notation layer and every output format (terminal, JSON, Markdown, pictures).

May import: ``kinsolve.checking``, ``kinsolve.derivation``, ``kinsolve.model``, ``kinsolve.symbolic``,
``kinsolve.errors``; never a solver or a loader.
"""
