"""Batch grading of exercise sheets: students' answers against kinsolve's own derivations.

The data flows one way, as in the rest of kinsolve::

    sheet YAML --load_sheet--> Sheet --prepare--> AnswerKey (each problem solved once)
    submission files --read_submission--> Submission --grade_submission--> SubmissionResult
    CourseResult --analyse--> Analysis (item figures, common wrong answers)
    --> grades.csv (export), feedback/*.md (feedback), summary.md and .csv (summary),
        score_distribution.svg and .png (histogram), terminal

Modules: ``sheet`` (the sheet format), ``key`` (the answer key), ``submission``
(reading untrusted files), ``followthrough`` (a step's own recursion re-applied to a
student's values: follow-through from the step graph), ``grade`` (one submission), ``sets`` (items that grade a singular set), ``runner`` (worker processes and a
time budget per submission), ``results``, ``analytics`` (what the course did per item),
``export``, ``feedback``, ``summary``, ``histogram`` (matplotlib), ``terminal`` (every
piece of text through :mod:`kinsolve.present.escape`), ``output`` (the outputs replaced as
one set), ``run`` (the ``kinsolve grade`` command).  Only ``output`` writes files.  Every comparison -- random points, tolerance, the exact test, verdicts --
is the checking core's (:mod:`kinsolve.checking`), the one the answer key of a problem
file uses too.

May import: ``present``, ``io``, ``checking``, ``solvers`` and every layer below them; not
``app`` (a sibling) or ``cli``.
"""
