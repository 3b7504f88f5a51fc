"""Use cases that tie the layers together: solve a file, build and write reports.

May import: every layer below it (``present``, ``io``, ``checking``, ``solvers`` ...); not ``grading`` or ``cli``.
"""
