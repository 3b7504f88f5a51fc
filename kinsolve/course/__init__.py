"""Courses: a randomised sheet handed out (a variant per student, its reports and manifest) and
exported to a learning platform (Moodle XML).  Above the use cases: it joins reports (``app``) and
sheets, variants and keys (``grading``)."""
