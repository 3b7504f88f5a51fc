"""Use cases that tie the layers together: the load -> solve -> check pipeline (``pipeline``) and
the reports on disk (``report``).

May import: ``present``, ``io``, ``checking``, ``solvers`` and every layer below them; not
``grading`` (a sibling) or ``cli``.
"""
