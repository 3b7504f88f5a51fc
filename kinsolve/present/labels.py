r"""Labels and notes in the lecture's notation: a step's quantity and frames -> ${}^3f_3$, ``³f₃``.

Every renderer (terminal, JSON ``latex`` fields, Markdown, grading feedback) names a step with
:func:`label`, words its notes with :func:`note_text` and its group with :func:`group_title`,
so the same quantity has the same symbol everywhere: ${}^i_jR$ and ${}^i_jT$ (``ⁱⱼR``) for a
rotation and a transform, ${}^if_i$ for a quantity in a frame.  The formula a step applied is
written by :mod:`kinsolve.present.formulas`.

>>> from kinsolve.derivation import Quantity, make_step
>>> label(make_step("n_3", Quantity.N, [0, 0, 0], {}, frame=3, of=3))
Formula(latex='{}^{3}n_{3}', text='³n₃')
>>> label(make_step("R_4_0", Quantity.R, [[1]], {}, frame=4, of=(4, 0))).text
'⁴₀R'
"""
from __future__ import annotations

import math

from ..checking.answer_key import Skip
from ..checking.verdicts import Reason
from ..derivation import Note, NoteCode, Quantity, Recursion, Step
from ..derivation.ids import Unfinished
from ..model.robot import Convention
from ..model.tasks import TASK_ROWS, Method
from .notation import Formula, frame_label, length_text, number, sub, sup, text
from .verdicts import how, value_text, why_text

# the task-space rows as the notation writes them
ROW_LATEX = dict(zip(TASK_ROWS, ("v_x", "v_y", "v_z", r"\omega_x", r"\omega_y", r"\omega_z")))
ROW_TEXT = dict(zip(TASK_ROWS, ("vx", "vy", "vz", "ωx", "ωy", "ωz")))
GROUP_TITLES = {Method.VELOCITY: "velocity propagation", Method.FORCE: "force propagation",
                Method.GEOMETRIC: "geometric"}
METHOD_SUFFIX = {Method.VELOCITY: " (velocities)", Method.FORCE: " (forces)", Method.GEOMETRIC: " (geometric)"}
DET_LABELS = {Recursion.DET: Formula(r"\det J", "det J"), Recursion.DET_JTJ: Formula(r"\det(J^TJ)", "det(JᵀJ)"),
              Recursion.DET_JJT: Formula(r"\det(JJ^T)", "det(JJᵀ)")}
FIXED = {Quantity.TWIST_RATE: Formula(r"\dot y", "ẏ"), Quantity.JOINT_RATES: Formula(r"\dot q", "q̇"),
         Quantity.J_INV: Formula(r"J^{-1}", "J⁻¹"), Quantity.MASS_MATRIX: Formula("M(q)", "M(q)"),
         Quantity.CORIOLIS: Formula(r"C(q, \dot q)", "C(q, q̇)"), Quantity.GRAVITY_TORQUES: Formula("g(q)", "g(q)"),
         Quantity.JOINT_ACCELERATIONS: Formula(r"\ddot q", "q̈")}
# the DH table's columns and a row's transform, per convention (keyed by its transform's formula)
DH_COLUMNS = {Recursion.LINK_TRANSFORM_STANDARD: {"theta": ("θᵢ", r"\theta_i"), "d": ("dᵢ", "d_i"),
                                                  "a": ("aᵢ", "a_i"), "alpha": ("αᵢ", r"\alpha_i")},
              Recursion.LINK_TRANSFORM_MODIFIED: {"alpha": ("αᵢ₋₁", r"\alpha_{i-1}"), "a": ("aᵢ₋₁", "a_{i-1}"),
                                                  "d": ("dᵢ", "d_i"), "theta": ("θᵢ", r"\theta_i")}}
LINK_TRANSFORMS = {Recursion.LINK_TRANSFORM_STANDARD: r"R_z(\theta_i)\,T_z(d_i)\,T_x(a_i)\,R_x(\alpha_i)",
                   Recursion.LINK_TRANSFORM_MODIFIED: r"R_x(\alpha_{i-1})\,T_x(a_{i-1})\,R_z(\theta_i)\,T_z(d_i)"}


def pair(letter: str, i: int, j: int) -> Formula:
    r"""A quantity between two frames, ${}^i_jR$ or ${}^i_jT$ (frame j seen from frame i).

    >>> pair("T", 0, 4)
    Formula(latex='{}^{0}_{4}T', text='⁰₄T')
    """
    return Formula(f"{{}}^{{{i}}}_{{{j}}}{letter}", f"{sup(i)}{sub(j)}{letter}")


def in_frame(symbol: str, frame, of=None) -> Formula:
    r"""A quantity of ``of`` in ``frame``: ${}^3f_3$, ${}^1\omega_2$ (``symbol``: f, n, omega, v, u, P ...)."""
    return Formula(*frame_label(symbol, frame, of))


# the accelerations and a link's loads: (LaTeX, text) of the letter; the centre of mass's is subscripted C_j
DYNAMIC = {Quantity.OMEGA_DOT: (r"\dot\omega", "ω̇"), Quantity.V_DOT: (r"\dot v", "v̇"),
           Quantity.F_INERTIAL: ("F", "F"), Quantity.N_INERTIAL: ("N", "N"), Quantity.WEIGHT: ("W", "W")}


def dynamic_label(q: Quantity, frame, of) -> Formula:
    r"""${}^i\dot\omega_j$, ${}^i\dot v_j$, ${}^iF_i$, ${}^iN_i$ and ${}^i\dot v_{C_i}$.

    >>> dynamic_label(Quantity.VC_DOT, 2, 2)
    Formula(latex='{}^{2}\\dot v_{C_{2}}', text='²v̇_C₂')
    """
    if q is Quantity.VC_DOT:
        return Formula(rf"{{}}^{{{frame}}}\dot v_{{C_{{{of}}}}}", f"{sup(frame)}v̇_C{sub(of)}")
    tex, txt = DYNAMIC[q]
    return Formula(f"{{}}^{{{frame}}}{tex}_{{{of}}}", f"{sup(frame)}{txt}{sub(of)}")


def label(step: Step) -> Formula:
    """The step's symbol: its quantity with its frame (superscript) and what it belongs to (subscript)."""
    q, m = step.quantity, step.frame
    if q in (Quantity.F, Quantity.N, Quantity.OMEGA, Quantity.V):
        return in_frame({Quantity.F: "f", Quantity.N: "n", Quantity.OMEGA: "omega", Quantity.V: "v"}[q], m, step.of)
    if q in DYNAMIC or q is Quantity.VC_DOT:
        return dynamic_label(q, m, step.of)
    if q is Quantity.GRAVITY:
        return Formula(f"{{}}^{{{m}}}g", f"{sup(m)}g")
    if q in (Quantity.F_Z, Quantity.N_Z):
        letter = "f" if q is Quantity.F_Z else "n"
        base = in_frame(letter, m, step.of)
        return Formula(f"{{}}^{{{m}}}{letter}_{{{step.of}z}}", base.text + "z")
    if q is Quantity.TAU:
        return Formula(r"\tau", "τ") if step.of is None else Formula(rf"\tau_{{{step.of}}}", "τ" + sub(step.of))
    if q in (Quantity.T, Quantity.R):
        return pair(q.value, *step.of)
    if q is Quantity.P:
        return in_frame("P", m, step.of)
    if q is Quantity.POINT:
        return Formula(f"{{}}^{{{m}}}p", f"{sup(m)}p")
    if q is Quantity.J:
        return _jacobian_label(step)
    if q in (Quantity.J_V, Quantity.J_W):
        tex, txt = ("J_v", "J_v") if q is Quantity.J_V else (r"J_\omega", "J_ω")
        return Formula(f"{{}}^{{{m}}}{tex}", f"{sup(m)}{txt}")
    if q is Quantity.TWIST:
        return Formula(rf"\begin{{pmatrix}}{{}}^{{{m}}}v\\{{}}^{{{m}}}\omega\end{{pmatrix}}", f"({sup(m)}v, {sup(m)}ω)")
    if q is Quantity.WRENCH:
        return Formula(rf"{{}}^{{{m}}}\mathcal{{F}}", f"{sup(m)}F")
    if q is Quantity.DET:
        return DET_LABELS.get(step.recursion, DET_LABELS[Recursion.DET])
    if q is Quantity.LOST_DIRECTION:
        return Formula(rf"{{}}^{{{m}}}\hat u_{{{step.of}}}", f"lost direction {step.of}")
    return FIXED[q]


def _jacobian_label(step: Step) -> Formula:
    """ᵐJ; on selected rows ${}^mJ_{v_x, v_y}$ (``J (vx, vy)``); a method's own J says which method."""
    m = step.frame
    if step.components:
        rows = ", ".join(ROW_LATEX[r] for r in step.components)
        return Formula(rf"{{}}^{{{m}}}J_{{{rows}}}", f"J ({', '.join(step.components)})")
    return Formula(rf"{{}}^{{{m}}}J", f"{sup(m)}J{METHOD_SUFFIX.get(step.method, '')}")


def group_title(method: Method | None) -> str:
    """The heading of a group of steps (a Jacobian method's), '' for the ungrouped."""
    return GROUP_TITLES.get(method, "")


def dh_columns(convention: Convention) -> tuple[tuple[str, str, str], ...]:
    """(row field, text head, LaTeX head) of the DH table, in the convention's printed order."""
    heads = DH_COLUMNS[convention.transform]
    return tuple((name, *heads[name]) for name in convention.columns)


def link_transform(convention: Convention) -> str:
    """The LaTeX of a row's transform ${}^{i-1}T_i$ in the convention."""
    return LINK_TRANSFORMS[convention.transform]


# --- notes --------------------------------------------------------------------------------------------

def _selection(note: Note) -> str:
    parts = []
    if note["dropped"]:
        parts.append(f"rows {', '.join(note['dropped'])} are identically zero and left out")
    if note["reduced"]:
        count, joints = note["reduced"]
        parts.append(f"{count} rows for {joints} joints: analysing the translational rows "
                     f"{', '.join(note['rows'])} (name others with rows:)")
    if note["measure_frame"]:
        taken, asked = note["measure_frame"]
        parts.append(f"J in frame {taken}, where it has the most zeros (the rank measure does not depend on the "
                     f"frame); the lost directions are given in frame {asked}")
    return "; ".join(parts)


def _disagree(note: Note) -> str:
    cells = ", ".join(f"({TASK_ROWS[r]}, q{c + 1})" for r, c in note["cells"])
    return f"the {note['method']} method disagrees with the {note['reference']} method at {cells}"


def _refused(note: Note) -> str:
    where = "singular" if note["singular"] else "near a singularity"
    return (f"refused the plain inverse: the configuration is {where} (σ_min = {note['sigma_min']:.3g}, "
            f"σ_max = {note['sigma_max']:.3g}); damped least squares with λ = {note['damping']:.3g}")


def _too_large(n) -> str:
    generic = "generic constant angles, " if n.get("generic", True) else ""
    if n["recursion"] is Recursion.INVERSE:
        return (f"the symbolic J⁻¹ of this arm ({generic}{n['joints']} joints) is too large to derive within "
                f"{n['seconds']:g} s: the joint rates are solved numerically")
    return (f"the symbolic {DET_LABELS[n['recursion']].text} of this arm ({generic}{n['joints']} "
            f"joints) is too large to derive within {n['seconds']:g} s: singular configurations are not derived; "
            "the configuration is analysed numerically")


def _unfinished_part(part, detail, measure: str, robot) -> str:
    if part is Unfinished.FACTORS:
        return f"the factors of {measure} (it is split only where it is a product: exact factors, perhaps not irreducible)"
    if part is Unfinished.CLOSED_FORM:
        return f"a closed-form solution of {text(detail, robot)} = 0 (the condition is decided numerically)"
    return f"the symbolic lost direction of singularity {detail} (given numerically)"


def _unfinished(n, robot=None) -> str:
    measure = DET_LABELS[n["recursion"]].text
    parts = "; ".join(_unfinished_part(part, detail, measure, robot) for part, detail in n["parts"])
    return f"not finished within {n['seconds']:g} s each, and done numerically instead: {parts}"


def _never_zero(n, robot=None) -> str:
    joints = ", ".join(text(q, robot) for q in n["joints"])
    return (f"no configuration satisfies {text(n['factor'], robot)} = 0: over every turn of {joints} it keeps its "
            f"sign and |…| ≥ {n['bound']:.3g} (a grid with a bound on its slope), so it is no singular set")


def _no_real_solution(n, robot=None) -> str:
    given = ", ".join(f"{text(s)} = {length_text(v)}" for s, v in n["given"])
    return (f"no real solution for the given lengths: {text(n['factor'], robot)} = 0 needs "
            f"{text(n['trig'], robot)} = {text(n['ratio'], robot)} = {number(n['value'], 4)} ({given}), "
            "beyond ±1, so it is no singular set")


def closed_form_text(joint, values, robot=None) -> str:
    """``θ₃ = ±arccos(-l1/l3)`` for two values of opposite sign, else ``θ₃ = a, b``."""
    values = tuple(values)
    if len(values) == 2 and values[1] == -values[0]:
        return f"{text(joint)} = ±{text(values[0], robot)}"
    return f"{text(joint)} = " + ", ".join(text(v, robot) for v in values)


def _real_where(n, robot=None) -> str:
    ratio = -n["ratio"] if n["ratio"].could_extract_minus_sign() else n["ratio"]
    sets = ", ".join(str(i) for i in n["sets"])
    return (f"{closed_form_text(n['joint'], n['values'], robot)} (singularit{'ies' if len(n['sets']) > 1 else 'y'} "
            f"{sets}) holds where |{text(ratio, robot)}| ≤ 1; for other lengths {text(n['factor'], robot)} = 0 "
            "has no real solution")


def _in_intermediates(n) -> str:
    if n["recursion"] is Recursion.INVERSE:
        what, then = "J⁻¹", "the joint rates are solved numerically"
    else:
        what = DET_LABELS[n["recursion"]].text
        then = "singular configurations are not derived; the configuration is analysed numerically"
    return f"J of this arm is written with intermediate quantities (u1, u2, …): its symbolic {what} is not formed; " + then


NOTES = {
    NoteCode.BEYOND_WRENCH: lambda n: f"joint {n['joint']} lies beyond frame {n['frame']}",
    NoteCode.TOOL_FORCE_Z: lambda n: "force along the tool's z axis",
    NoteCode.TOOL_MOMENT_Z: lambda n: "moment about the tool's z axis",
    NoteCode.ROW_SELECTION: _selection,
    NoteCode.METHODS_AGREE: lambda n: f"the {', '.join(map(str, n['methods']))} methods give the same Jacobian",
    NoteCode.METHODS_DISAGREE: _disagree,
    NoteCode.PARAMETER_SINGULAR: lambda n, robot=None: (f"J is singular for every configuration when "
                                                        f"{text(n['factor'], robot)} = 0"),
    NoteCode.NO_SINGULARITY: lambda n: "no configuration makes the selected rows lose rank",
    NoteCode.SYMBOLS_IN_J: lambda n: "the configuration leaves symbols in J: give numeric parameters for the numbers",
    NoteCode.NEAR_SINGULAR: lambda n: f"near a singularity: σ_min = {n['sigma_min']:.3g} ≤ {n['threshold']:g}·σ_max",
    NoteCode.INVERSE_REFUSED: _refused,
    NoteCode.NULL_SPACE: lambda n: (f"{n['count']} joint motion(s) leave the end point still (the null space of J); "
                                    "any of them may be added"),
    NoteCode.NEEDS_VALUES: lambda n: "symbols remain in J or ẏ: the numeric solution needs a configuration and values",
    NoteCode.NOT_SIMPLIFIED: lambda n: (f"{n['count']} expression(s) took longer than {n['seconds']:g} s to simplify "
                                        "and are shown as derived: exact, not simplified"),
    NoteCode.SYMBOLIC_TOO_LARGE: _too_large,
    NoteCode.IN_INTERMEDIATES: _in_intermediates,
    NoteCode.UNFINISHED: _unfinished,
    NoteCode.NEVER_ZERO: _never_zero,
    NoteCode.NO_REAL_SOLUTION: _no_real_solution,
    NoteCode.REAL_WHERE: _real_where,
    NoteCode.GRAVITY_AS_ACCELERATION: lambda n: ("gravity as an acceleration: the base is given ⁰v̇₀ = −g⃗, so "
                                                 "every link's inertial force carries its weight"),
    NoteCode.INERTIA_INCONSISTENT: lambda n: (f"the inertia tensor of link {n['row']} is not a body's: "
                                              + ("it is not positive semidefinite" if n['reason'] == "not_psd"
                                                 else "its principal moments break the triangle inequality "
                                                      "I₁ + I₂ ≥ I₃")
                                              + f" (principal moments {', '.join(f'{x:g}' for x in n['moments'])}); "
                                              "derived as given"),
    NoteCode.GRAVITY_LOAD: lambda n: ("each link's weight mᵢ·g⃗ acts at its centre of mass (links "
                                      + ", ".join(map(str, n['links'])) + "): τ holds the arm against gravity too"),
    NoteCode.ALWAYS_SINGULAR: lambda n: (f"{DET_LABELS[n['recursion']].text} is identically zero: the selected rows "
                                         "lose rank at every configuration"),
    NoteCode.EOM_ROUTE: lambda n: ("τ = M(q)q̈ + C(q, q̇)q̇ + g(q) from the Newton–Euler τ: M is its coefficients of "
                                   "q̈, g its value at rest (q̇ = q̈ = 0), and C follows from M by the Christoffel "
                                   "symbols. C is not unique (another C' with C'q̇ = Cq̇ gives the same τ): this is "
                                   "the one for which Ṁ − 2C is skew-symmetric"),
    NoteCode.FRICTION_APART: lambda n: ("the drives' friction τ_f = B·q̇ + T_c·sign q̇ is part of neither C nor g: "
                                        "τ = Mq̈ + Cq̇ + g + τ_f (the motors' G²·I_m is part of M)"),
    NoteCode.MASS_MATRIX_SYMMETRIC: lambda n: ("M is symmetric (exactly)" if n.get("exact") else
                                               f"M is symmetric (checked at {n['states']} random states; largest "
                                               f"|M − Mᵀ| relative to M: {n['largest']:.1e})"),
    NoteCode.SKEW_SYMMETRIC: lambda n: (f"Ṁ − 2C is skew-symmetric (checked at {n['states']} random states; "
                                        f"largest |N + Nᵀ| relative to Ṁ: {n['largest']:.1e})"),
    NoteCode.EQUATIONS_MATCH: lambda n: (f"Mq̈ + Cq̇ + g{' + τ_f' if n.get('friction') else ''} equals the Newton–Euler τ (checked at {n['states']} "
                                         f"random states; largest difference relative to τ: {n['largest']:.1e})"),
    NoteCode.MASS_MATRIX_POSITIVE_DEFINITE: lambda n: (f"M is positive definite here: its eigenvalues lie from "
                                                       f"{n['smallest']:.4g} to {n['largest']:.4g}"),
    NoteCode.MASS_MATRIX_NOT_POSITIVE_DEFINITE: lambda n: (f"M is not positive definite here (smallest eigenvalue "
                                                           f"{n['smallest']:.4g}): no body has these inertial "
                                                           "parameters"),
    NoteCode.EOM_IDENTITY_FAILED: lambda n: (
        "M is not symmetric (entries " + ", ".join(f"({k}, {j})" for k, j in n['cells']) + ")"
        if n['identity'] == "symmetric" else
        ("Ṁ − 2C is not skew-symmetric" if n['identity'] == "skew" else "Mq̈ + Cq̇ + g + τ_f differs from the "
         "Newton–Euler τ") + f" (largest relative difference {n['largest']:.1e} at {n['states']} random states)"),
}


def note_text(note: Note, robot=None) -> str:
    """A coded note in words.

    >>> note_text(Note.of(NoteCode.BEYOND_WRENCH, joint=3, frame=2))
    'joint 3 lies beyond frame 2'
    """
    words = NOTES[note.code]
    return words(note, robot) if note.code in ROBOT_NOTES else words(note)


# notes that print an expression of joint angles: abbreviated ($s_3$) for the robot, as everywhere else
ROBOT_NOTES = (NoteCode.PARAMETER_SINGULAR, NoteCode.UNFINISHED, NoteCode.NEVER_ZERO, NoteCode.NO_REAL_SOLUTION,
               NoteCode.REAL_WHERE)


def conditioning_rows(c, rows: tuple[str, ...], joints: int) -> list[tuple[str, str]]:
    """(what, value) of the numbers at the configuration (a :class:`Conditioning` of J on ``rows``
    with ``joints`` columns), in words: the rank, the singular values, the condition number, the
    manipulability, det J (square J) and the direction of σ_min (lost there when the rank drops)."""
    gram = "JᵀJ" if len(rows) > joints else "JJᵀ"
    out = [("rank", f"{c.rank} of {min(len(rows), joints)}"), ("σ_min", number(c.sigma_min)),
           ("σ_max", number(c.sigma_max)),
           ("condition number σ_max/σ_min", number(c.condition_number) if c.condition_number else "∞ (singular)"),
           (f"manipulability √det({gram})", number(c.manipulability))]
    if c.det_value is not None:
        out.append(("det J", number(c.det_value)))
    if c.sigma_min_direction:
        names = ", ".join(ROW_TEXT[r] for r in rows)
        out.append((f"direction of σ_min ({names})", "(" + ", ".join(number(x) for x in c.sigma_min_direction) + ")"))
    return out


KINDS = {"boundary": "workspace boundary", "interior": "inside the workspace", "unknown": "no point found to classify"}


def step_note(step: Step, derivation) -> str:
    """What a renderer says beside a step ('' for nothing): its coded note, or for a lost direction
    the kind of its singularity and whether the rank drop was confirmed."""
    if step.quantity is Quantity.LOST_DIRECTION:
        item = derivation.result.singularities[step.of - 1]
        kind = KINDS[str(item.kind)] + (f" (arm {item.shape})" if item.shape else "")
        check = "rank drops there (σ_min < 1e-9)" if item.verified else "not confirmed numerically"
        return (f"singularity {step.of}, {kind}; {check}; below: the condition, then the lost direction in frame "
                f"{step.frame}{numbers_at(item, derivation.robot)}")
    return note_text(step.note, derivation.robot) if step.note is not None else ""


def numbers_at(item, robot) -> str:
    """Where the numbers of a lost direction belong: '' where it has none; ', numbers at the given
    configuration, θ₃ on the set' (completed with the set's value); ', in numbers at θ₁ = -28.6°, … (a
    point of the set)'; with the lengths drawn for them."""
    if not item.at:
        return ""
    drawn = ", ".join(f"{text(s)} = {length_text(v)}" for s, v in item.drawn)
    drawn = f"lengths drawn, the problem gives none: {drawn}" if drawn else ""
    if not item.chosen:
        fixed = ", ".join(text(q) for q, _ in item.fixed)
        return ", numbers at the given configuration" + (f", {fixed} on the set" if fixed else "") + \
            (f" ({drawn})" if drawn else "")
    point = ", ".join(f"{text(q)} = {_value_text(q, v, robot)}" for q, v in item.at)
    return f", in numbers at {point} (a point of the set" + (f"; {drawn})" if drawn else ")")


def _value_text(q, value: float, robot) -> str:
    """A computed joint value: an angle in degrees (4 digits)."""
    return f"{number(float(value) * 180 / math.pi, 4)}°" if robot.is_angle(q) else number(float(value), 4)


# --- answer-key checks ----------------------------------------------------------------------------

def _option_value(name: str, value) -> str:
    """An option's value as a command line writes it: ``frame 0``, ``method geometric``, ``rows vx, vy``."""
    if value is None:
        return "all" if name == "method" else "the default"
    if isinstance(value, tuple) and all(isinstance(v, str) for v in value):
        return ",".join(value)
    if hasattr(value, "position"):
        return "a tool"
    return str(value)


def _changes(changed) -> tuple[str, str]:
    """(what the file asks, what the command asks), e.g. ('frame 4', '--frame 0')."""
    pairs = [(f"{name} {_option_value(name, old)}", f"--{name} {_option_value(name, new)}")
             for name, old, new in changed]
    return ", ".join(p[0] for p in pairs), " ".join(p[1] for p in pairs)


def _skip_text(check) -> str:
    """Why an answer-key item was not checked."""
    question = check.question
    if check.skip is Skip.OTHER_TASK:
        return f"not checked: the key answers the file's task ({question.task}), not this command's"
    if check.skip is Skip.NOT_DERIVED:
        options = question and (question.route or question.changed)
        return f"not checked: not derived with {_changes(options)[1]}" if options else "not derived here, not checked"
    asked, options = _changes(question.changed)
    return f"not checked: the key answers the file's question ({asked}); {options} asks for another quantity"


def _entry_place(entry, shape: tuple[int, int]) -> str:
    """Where an entry is: ``row 2, column 3`` in a matrix, ``entry 2`` in a vector (counted from 1)."""
    if shape[1] > 1:
        return f"row {entry.row + 1}, column {entry.column + 1}: "
    if shape[0] > 1:
        return f"entry {entry.row + 1}: "
    return ""


def _entry_text(entry, robot) -> str:
    """One entry of a check in words, with the key's and the derived value."""
    if entry.ok:
        return how(entry.reason) or entry.reason.value
    expected = length_text(entry.expected) if not entry.expected.free_symbols else text(entry.expected, robot)
    got = text(entry.got, robot)
    if entry.reason is Reason.FORMULA_EXPECTED:
        return (f"expected {expected}, a number, but the result is a formula here (no configuration to "
                f"evaluate it at): got {got}")
    constant = not entry.got.free_symbols
    if not entry.expected.free_symbols and (constant or entry.value is not None):   # compared as numbers
        value = entry.value if entry.value is not None else complex(entry.got)
        shown = f"expected {value_text(complex(entry.expected))}, got {value_text(value)}"
        return shown if constant else f"{shown} (the value of {got} at the configuration)"
    return f"{why_text(entry.why, entry.values) or entry.reason.value}: expected {expected}, got {got}"


def check_detail(check, robot=None) -> str:
    """An answer-key check in words: ``matches``, each wrong entry with where it is (``row 2,
    column 3``, counted from 1), the key's and the derived value, or why the item was skipped."""
    if check.skipped:
        return _skip_text(check)
    wrong = [f"{_entry_place(e, check.shape)}{_entry_text(e, robot)}" for e in check.entries if not e.ok]
    if wrong:
        return "; ".join(wrong)
    noted = [f"{_entry_place(e, check.shape)}{_entry_text(e, robot)}" for e in check.entries]
    return "matches" + (f" ({'; '.join(noted)})" if noted else "")
