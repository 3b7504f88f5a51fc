"""Presenters: the one notation layer and every output format.

``notation`` (the one LaTeX and Unicode printer), ``labels`` (a step's symbol, notes, group
titles), ``formulas`` (the formula a step applied, written out), ``escape``, ``terminal``,
``layout`` (the terminal tables' widths and the form of each matrix), ``json``, ``markdown``,
``scene`` (figure data computed from the model) and ``figures``
(matplotlib: draws a scene, computes nothing).

May import: ``kinsolve.checking``, ``kinsolve.kinematics``, ``kinsolve.derivation``,
``kinsolve.model``, ``kinsolve.symbolic``, ``kinsolve.errors``; never a solver, never ``io``
(a sibling).
"""
