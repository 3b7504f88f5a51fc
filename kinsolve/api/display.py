"""How a derivation, a step, a result and a robot show themselves in a notebook.

Each is written by the report's own presenters: the Markdown of :mod:`kinsolve.present.markdown`,
turned into HTML with MathML and inline SVG pictures by :mod:`kinsolve.present.html` -- so a
notebook shows what an HTML report shows, escaped the same way.  A derivation is short: the
problem, the givens, the picture and the results, with the steps folded in a ``<details>``.
"""
from __future__ import annotations

import re

from . import outputs

WRAP = '<div class="kinsolve">{}</div>'
_BODY_RE = re.compile(r"<body>\n?(.*)</body>", re.DOTALL)


def _html(markdown: str) -> str:
    from ..present.html import render_body
    return render_body(markdown, {})


def _body(page: str) -> str:
    """The body of a whole HTML page."""
    found = _BODY_RE.search(page)
    return found.group(1) if found else page


def steps_markdown(derivation) -> str:
    """The link transforms and the steps, numbered, as the report writes them."""
    from ..present.markdown import link_transform_lines, steps_section
    d = derivation.model
    lines = link_transform_lines(d.robot, d, 3)
    if d.steps:
        lines += steps_section(d, 3)[0]
    return "\n".join(lines)


def derivation_html(derivation) -> str:
    """The report without its steps (pictures inline), then the steps in a ``<details>``."""
    page = outputs.report([derivation.solution], fmt="html", steps=False, audience="key")
    steps = steps_markdown(derivation)
    count = len(derivation.model.steps)
    folded = (f"<details><summary>The steps ({count})</summary>\n{_html(steps)}</details>"
              if steps.strip() else "")
    return WRAP.format(_body(page) + folded)


def derivation_markdown(derivation) -> str:
    """The Markdown report without its steps or pictures."""
    markdown = outputs.report([derivation.solution], fmt="md", steps=False, audience="key", pictures=False)
    return markdown.split("\n", 1)[1] if markdown.startswith("<!--") else markdown


def step_latex(step) -> str:
    """``$$ label = value $$`` and its numbers at the configuration where it has them."""
    from ..present.markdown import numeric_latex, symbolic_latex
    robot = step.derivation.robot
    tex = [f"{step.latex} = {symbolic_latex(step.model, robot)}"]
    numeric = numeric_latex(step.model, robot) if step.value is not None else None
    if numeric is not None and numeric != tex[0].split(" = ", 1)[1]:
        tex.append(f"{step.latex} = {numeric}")
    return "$$" + r" \qquad ".join(tex) + "$$"


def step_html(step) -> str:
    from ..present.html import mathml
    return WRAP.format(mathml(step_latex(step)[2:-2], display=True))


def result_markdown(result) -> str:
    from ..present.markdown import result_section
    return "\n".join(result_section(result.derivation, 3)).strip()


def result_html(result) -> str:
    return WRAP.format(_html(result_markdown(result)))


def robot_markdown(robot) -> str:
    """Name, convention, where it came from, and the DH table."""
    from ..present.escape import markdown_text
    from ..present.markdown import robot_lines
    from ..present.origin import origin_text
    origin = f"Robot {markdown_text(origin_text(robot.origin))}." if robot.origin.kind != "python" else ""
    return "\n".join(robot_lines(robot.model, origin))


def robot_html(robot) -> str:
    return WRAP.format(_html(robot_markdown(robot)))
