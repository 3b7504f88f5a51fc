"""A solved problem in Python: the derivation, its typed result, its steps by name, its outputs.

A :class:`Derivation` wraps what the command line derives (:class:`kinsolve.app.pipeline.Solution`:
the problem, the :class:`kinsolve.derivation.Derivation` and the answer-key checks); it is frozen --
:meth:`Derivation.at` derives the problem again at other values and returns a new one.  Its
result's quantities are sympy matrices (``d.result.tau``), its steps are found by name
(``d.steps["n_1"]``), and it writes what the command line writes: ``to_json()`` (``--json``),
``to_text()`` (the terminal), ``to_markdown()`` and ``to_html()`` (``kinsolve report``).  In a
notebook it shows itself (:mod:`kinsolve.api.display`).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Iterator, Mapping

from ..app.pipeline import Solution
from . import outputs


@dataclass(frozen=True)
class Step:
    """One step of a derivation: its name, symbol, formula, symbolic value (``expression``, a sympy
    matrix) and value at the configuration (``value``, rows of floats, or None where symbols remain)."""

    model: Any                  # kinsolve.derivation.Step
    derivation: Any             # the kinsolve.derivation.Derivation it belongs to

    @property
    def name(self) -> str:
        return self.model.name

    @property
    def expression(self):
        """The symbolic value: an ImmutableMatrix (a column for a vector, 1x1 for a scalar)."""
        return self.model.expression

    @property
    def value(self):
        """The value at the configuration as a numpy array of the expression's shape (None: symbols remain)."""
        import numpy as np
        value = self.model.value
        if value is None or any(x is None for row in value for x in row):
            return None
        return np.array(value, dtype=float)

    @property
    def label(self) -> str:
        """The quantity's symbol as the terminal writes it (``¹n₁``)."""
        from ..present.labels import label
        return label(self.model).text

    @property
    def latex(self) -> str:
        """The quantity's symbol in LaTeX (``{}^{1}n_{1}``)."""
        from ..present.labels import label
        return label(self.model).latex

    @property
    def formula(self) -> str | None:
        """The formula the step applied, in LaTeX (None: a given)."""
        from ..present.formulas import formula
        applied = formula(self.model, self.derivation)
        return applied.latex if applied else None

    def __repr__(self) -> str:
        return f"<Step {self.name} {self.label} = {self.expression.tolist()}>"

    def _repr_latex_(self) -> str:
        from .display import step_latex
        return step_latex(self)

    def _repr_html_(self) -> str:
        from .display import step_html
        return step_html(self)


class Steps(Mapping[str, Step]):
    """A derivation's steps by name, in the order they were computed (the result's quantities after);
    a step is also found by its symbol as the terminal writes it (``steps["¹n₁"]``)."""

    def __init__(self, derivation) -> None:
        self._derivation = derivation
        self._names = tuple(dict.fromkeys(s.name for s in derivation.computed()))

    def __getitem__(self, name: str) -> Step:
        step = self._derivation.quantity(name) or self._labelled(name)
        if step is None:
            from ..errors import InputError
            from ..io.yamlsource import unknown
            raise KeyError(InputError(unknown("step", name, self._names)).message())
        return Step(step, self._derivation)

    def _labelled(self, text: str):
        """The last step whose symbol is written ``text`` (``¹n₁``), if any."""
        from ..present.labels import label
        return next((s for s in reversed(self._derivation.computed()) if label(s).text == text), None)

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)

    def __repr__(self) -> str:
        return f"<Steps {', '.join(self._names)}>"


@dataclass(frozen=True)
class Result:
    """A derivation's typed result (:mod:`kinsolve.derivation.results`): a quantity by its name as a
    sympy matrix (``result.tau``), a data field as it is (``result.factors``); ``result.step("tau")``
    the quantity as a :class:`Step`; ``result.compile("J")`` its closed form as a numpy function."""

    model: Any                  # the task's result dataclass
    derivation: Any             # kinsolve.derivation.Derivation
    problem: Any                # kinsolve.model.problem.Problem

    @property
    def names(self) -> tuple[str, ...]:
        """The names of the result's quantities, in order."""
        return tuple(s.name for s in self.model.steps())

    def step(self, name: str) -> Step:
        for s in self.model.steps():
            if s.name == name:
                return Step(s, self.derivation)
        raise AttributeError(f"the {self.derivation.task} result has no quantity {name!r}; "
                             f"it has {', '.join(self.names)}")

    def __getattr__(self, name: str):
        if name.startswith("_"):
            raise AttributeError(name)
        if name in self.names:
            return self.step(name).expression
        fields = {f.name for f in dataclasses.fields(self.model)}
        if name in fields:
            return getattr(self.model, name)
        raise AttributeError(f"the {self.derivation.task} result has no field {name!r}; it has "
                             f"{', '.join(dict.fromkeys((*self.names, *sorted(fields))))}")

    def compile(self, name: str, *, parameters: bool = False):
        """The quantity ``name``'s closed form as a vectorised numpy function of the joint variables
        (:func:`kinsolve.api.compiled.compile`)."""
        from .compiled import compile_quantity
        return compile_quantity(self.step(name).expression, self.problem, parameters=parameters)

    def __repr__(self) -> str:
        return f"<{type(self.model).__name__} " + ", ".join(f"{n}={self.step(n).expression.tolist()}"
                                                           for n in self.names) + ">"

    def _repr_html_(self) -> str:
        from .display import result_html
        return result_html(self)

    def _repr_markdown_(self) -> str:
        from .display import result_markdown
        return result_markdown(self)


@dataclass(frozen=True)
class Derivation:
    """A solved problem: see the module.  ``solution`` is what the command line derives."""

    solution: Solution

    @property
    def model(self):
        """The :class:`kinsolve.derivation.Derivation` (steps, typed result, notes)."""
        return self.solution.derivation

    @property
    def problem(self):
        """The :class:`kinsolve.model.problem.Problem` that was solved."""
        return self.solution.problem

    @property
    def task(self) -> str:
        return self.model.task

    @property
    def result(self) -> Result:
        return Result(self.model.result, self.model, self.problem)

    @property
    def steps(self) -> Steps:
        return Steps(self.model)

    def step(self, name: str) -> Step:
        """A step (or a result quantity) by name, ``d.step("n_1")``, or by its symbol, ``d.step("¹n₁")``."""
        return self.steps[name]

    @property
    def checks(self) -> tuple:
        """The answer key's checks (:class:`kinsolve.checking.answer_key.Check`), item by item."""
        return self.solution.checks

    @property
    def key_skipped(self) -> bool:
        """True when other values were set (:meth:`at`, ``--set``): the file's answer key was not checked."""
        return self.solution.key_skipped

    @property
    def passed(self) -> bool:
        """True when nothing failed and every answer-key item that was checked matches."""
        return not self.findings()

    def findings(self) -> list[str]:
        """Every answer-key mismatch and failure, in words (what the command line prints on stderr)."""
        return self.solution.findings()

    def at(self, **values) -> "Derivation":
        """The problem derived again with other values (``d.at(theta2="30 deg")``): joint variables,
        robot parameters, joint rates -- what ``--set NAME=VALUE`` sets.  The answer key, which answers
        the file's question, is not checked then."""
        from ..app.pipeline import solve_problem
        from ..io.settings import apply_settings
        from .values import plain
        settings = tuple(f"{name}={_setting(plain(value, (name,)))}" for name, value in values.items())
        problem = apply_settings(self.problem, settings)
        solved = solve_problem(problem)
        skipped = self.solution.key_skipped or bool(self.problem.expected)
        return Derivation(dataclasses.replace(solved, key_skipped=skipped))

    def to_json(self, *, steps: bool = True) -> str:
        """The JSON the command line prints for ``kinsolve TASK FILE --json`` (``steps``: ``--no-steps``)."""
        return outputs.json_text(self.as_dict(steps=steps))

    def as_dict(self, *, steps: bool = True) -> dict:
        """:meth:`to_json` as Python data."""
        return outputs.task_json(self.solution, steps=steps)

    def to_text(self, width: int = 80, *, steps: bool = True) -> str:
        """The terminal rendering, laid out for ``width`` columns, without colour."""
        return outputs.terminal_text([self.solution], width, steps=steps)

    def to_markdown(self, *, audience: str = "solution", steps: bool = True) -> str:
        """The Markdown report (``kinsolve report FILE --stdout``; ``audience``: student, solution, key, answers)."""
        return outputs.report([self.solution], fmt="md", audience=audience, steps=steps)

    def to_html(self, *, audience: str = "solution", steps: bool = True, pictures: bool = True) -> str:
        """The HTML report page: MathML, and the pictures as inline SVG (``kinsolve report --format html``)."""
        return outputs.report([self.solution], fmt="html", audience=audience, steps=steps, pictures=pictures)

    def __repr__(self) -> str:
        return f"<Derivation {self.task} of {self.problem.robot.name}: {', '.join(self.result.names)}>"

    def _repr_html_(self) -> str:
        from .display import derivation_html
        return derivation_html(self)

    def _repr_markdown_(self) -> str:
        from .display import derivation_markdown
        return derivation_markdown(self)


def _setting(value) -> str:
    """A value of :meth:`Derivation.at` as the text of ``--set``."""
    if isinstance(value, (list, dict)):
        from ..errors import InputError
        raise InputError("expected one value (text or a number), got a list or mapping", file="<python>",
                         field="at")
    return str(value)
