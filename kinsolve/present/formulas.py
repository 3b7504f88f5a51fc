r"""The formula each step applied, written out: recursion identifiers -> LaTeX and Unicode text.

A step records its formula as a :class:`~kinsolve.model.formulas.Recursion` with the steps it
read; :func:`formula` writes it in the lecture's notation from the step's frames and its inputs'
labels (${}^3f_3 = {}^3_4R\,{}^4f_4$).  The standard and the modified DH convention use
different identifiers where the lecture and Craig write a formula differently (the offset
${}^iu_{i+1}$ or ${}^iP_{i+1}$; the link quantities in frame $i$ first), so the text follows the
robot's convention without asking for it.
"""
from __future__ import annotations

from typing import Callable

from ..derivation import Quantity, Recursion, Step
from ..model.robot import Joint
from .labels import ROW_LATEX, in_frame, label, link_transform, pair
from .notation import Formula, coefficient, latex, sub, sup, text

R_ = Recursion
GIVEN = Formula("given", "given")


def _equation(step: Step, body: Formula) -> Formula:
    """``label = body``."""
    own = label(step)
    return Formula(f"{own.latex} = {body.latex}", f"{own.text} = {body.text}")


def _fill(template: tuple[str, str], i, j, k=1) -> Formula:
    """Put frame numbers (and the rate scale ``k``) into a (LaTeX, text) template: ``@i``, ``@j``,
    ``@k``; in the text ``^@i`` and ``_@i`` become super- and subscripts.

    >>> _fill((r"a + @k\\dot\\theta_{@j}", "a + @kθ̇_@j"), 1, 2, -2).text
    'a - 2·θ̇₂'
    """
    k_tex, k_txt = coefficient(k)
    tex = template[0].replace("@i", str(i)).replace("@j", str(j)).replace("@k", k_tex).replace("+ -", "- ")
    txt = template[1].replace("@k", k_txt).replace("+ -", "- ")
    for mark, n in (("@i", i), ("@j", j)):
        txt = txt.replace("^" + mark, sup(n)).replace("_" + mark, sub(n))
    return Formula(tex, txt)


# --- the given, and formulas read off the inputs ------------------------------------------------------

def _given(step: Step, ctx) -> Formula | None:
    q = step.quantity
    if q in (Quantity.F, Quantity.N):
        return GIVEN
    if q is Quantity.GRAVITY:
        return Formula("given (gravity, in the base frame)", "given (gravity, in the base frame)")
    if q is Quantity.V_DOT:
        return Formula(r"-\vec g\;\text{(gravity as the base's acceleration)}", "−g⃗ (gravity as the base's acceleration)")
    if q in (Quantity.OMEGA, Quantity.V, Quantity.OMEGA_DOT):
        return Formula("given (the base)", "given (the base)")
    if q is Quantity.WRENCH:
        return Formula(f"a wrench at the end point, in frame {step.frame}",
                       f"a wrench at the end point, in frame {step.frame}")
    if q is Quantity.TWIST_RATE:
        return Formula("wanted", "wanted Cartesian velocity")
    return None


def _rotate(step: Step, ctx) -> Formula:
    source = ctx.input(step, 0)
    R = pair("R", step.frame, source.frame)
    return _equation(step, Formula(rf"{R.latex}\,{label(source).latex}", f"{R.text}·{label(source).text}"))


def _moment(step: Step, ctx) -> Formula:
    n_in, f_in = ctx.input(step, 0), ctx.input(step, 1)
    i, j = step.frame, n_in.frame
    R, u = pair("R", i, j), in_frame("u" if step.recursion is R_.MOMENT_U else "P", i, j)
    n, f = label(n_in), label(f_in)
    return _equation(step, Formula(rf"{R.latex}\,{n.latex} + {u.latex}\times{f.latex}",
                                   f"{R.text}·{n.text} + {u.text} × {f.text}"))


def _tool_moment(step: Step, ctx) -> Formula:
    n_in, f_in = ctx.input(step, 0), ctx.input(step, 1)
    k, w = step.frame, n_in.frame
    R, P, n, f = pair("R", k, w), in_frame("P", w, k), label(n_in), label(f_in)
    return _equation(step, Formula(rf"{R.latex}\,({n.latex} - {P.latex}\times{f.latex})",
                                   f"{R.text}·({n.text} - {P.text} × {f.text})"))


def _joint_load(step: Step, ctx) -> Formula:
    link = ctx.robot.link(step.of)
    a, q = link.axis_frame, "n" if link.joint is Joint.REVOLUTE else "f"
    k_tex, k_txt = coefficient(link.rate_scale)
    return _equation(step, Formula(rf"{k_tex}{{}}^{{{a}}}{q}_{{{a}}}\cdot{{}}^{{{a}}}\hat z_{{{a}}}",
                                   f"{k_txt}{in_frame(q, a).text} · ẑ"))


def _lever(step: Step, ctx) -> Formula:
    v_in, w_in = ctx.input(step, 0), ctx.input(step, 1)
    u = in_frame("u", step.frame, step.of)
    v, w = label(v_in), label(w_in)
    return _equation(step, Formula(rf"{v.latex} + {w.latex}\times{u.latex}", f"{v.text} + {w.text} × {u.text}"))


# the outward velocity formulas that name quantities of their own (i = j - 1, j = the joint)
OUTWARD = {
    R_.ANGULAR_RATE: (r"{}^{@i}\omega_{@i} + @k\dot\theta_{@j}\,{}^{@i}\hat z_{@i}", "^@iω_@i + @kθ̇_@j·^@iẑ_@i"),
    R_.LEVER_U_SLIDE: (r"{}^{@i}v_{@i} + {}^{@i}\omega_{@j}\times{}^{@i}u_{@j} + @k\dot d_{@j}\,{}^{@i}\hat z_{@i}",
                       "^@iv_@i + ^@iω_@j × ^@iu_@j + @kḋ_@j·^@iẑ_@i"),
    R_.ROTATE_RATE: (r"{}^{@j}_{@i}R\,{}^{@i}\omega_{@i} + @k\dot\theta_{@j}\,\hat z", "^@j_@iR·^@iω_@i + @kθ̇_@j·ẑ"),
    R_.ROTATE_LEVER: (r"{}^{@j}_{@i}R\,({}^{@i}v_{@i} + {}^{@i}\omega_{@i}\times{}^{@i}P_{@j})",
                      "^@j_@iR·(^@iv_@i + ^@iω_@i × ^@iP_@j)"),
    R_.ROTATE_LEVER_SLIDE: (r"{}^{@j}_{@i}R\,({}^{@i}v_{@i} + {}^{@i}\omega_{@i}\times{}^{@i}P_{@j}) + @k\dot d_{@j}\,\hat z",
                            "^@j_@iR·(^@iv_@i + ^@iω_@i × ^@iP_@j) + @kḋ_@j·ẑ"),
}


def _outward(step: Step, ctx) -> Formula:
    j = step.of
    return _equation(step, _fill(OUTWARD[step.recursion], j - 1, j, ctx.robot.link(j).rate_scale))


# --- the Newton–Euler formulas (i, j: the frames as each template says) -----------------------------------

_W = r"{}^{@i}\omega_{@i}"
_DW = r"{}^{@i}\dot\omega_{@i}"
_LEVER_ACC = (rf"{_DW}\times{{}}^{{@i}}P_{{@j}} + {_W}\times({_W}\times{{}}^{{@i}}P_{{@j}}) + {{}}^{{@i}}\dot v_{{@i}}",
              "^@iω̇_@i × ^@iP_@j + ^@iω_@i × (^@iω_@i × ^@iP_@j) + ^@iv̇_@i")
# outward: i = j - 1, j the row (as OUTWARD)
ACCELERATIONS = {
    R_.ROTATE_ANGULAR_ACCELERATION: (
        r"{}^{@j}_{@i}R\,{}^{@i}\dot\omega_{@i} + {}^{@j}_{@i}R\,{}^{@i}\omega_{@i}\times @k\dot\theta_{@j}\,\hat z"
        r" + @k\ddot\theta_{@j}\,\hat z",
        "^@j_@iR·^@iω̇_@i + ^@j_@iR·^@iω_@i × @kθ̇_@j·ẑ + @kθ̈_@j·ẑ"),
    R_.ANGULAR_ACCELERATION: (
        r"{}^{@i}\dot\omega_{@i} + {}^{@i}\omega_{@i}\times @k\dot\theta_{@j}\,{}^{@i}\hat z_{@i}"
        r" + @k\ddot\theta_{@j}\,{}^{@i}\hat z_{@i}",
        "^@iω̇_@i + ^@iω_@i × @kθ̇_@j·^@iẑ_@i + @kθ̈_@j·^@iẑ_@i"),
    R_.ROTATE_LEVER_ACCELERATION: (rf"{{}}^{{@j}}_{{@i}}R\,({_LEVER_ACC[0]})", f"^@j_@iR·({_LEVER_ACC[1]})"),
    R_.ROTATE_LEVER_ACCELERATION_SLIDE: (
        rf"{{}}^{{@j}}_{{@i}}R\,({_LEVER_ACC[0]}) + 2\,{{}}^{{@j}}\omega_{{@j}}\times @k\dot d_{{@j}}\,\hat z"
        r" + @k\ddot d_{@j}\,\hat z",
        f"^@j_@iR·({_LEVER_ACC[1]}) + 2·^@jω_@j × @kḋ_@j·ẑ + @kd̈_@j·ẑ"),
    R_.LEVER_ACCELERATION_SLIDE: (
        r"{}^{@i}\dot v_{@i} + {}^{@i}\dot\omega_{@i}\times{}^{@i}u_{@j} + {}^{@i}\omega_{@i}\times({}^{@i}\omega_{@i}"
        r"\times{}^{@i}u_{@j}) + 2\,{}^{@i}\omega_{@i}\times @k\dot d_{@j}\,{}^{@i}\hat z_{@i} + @k\ddot d_{@j}\,{}^{@i}\hat z_{@i}",
        "^@iv̇_@i + ^@iω̇_@i × ^@iu_@j + ^@iω_@i × (^@iω_@i × ^@iu_@j) + 2·^@iω_@i × @kḋ_@j·^@iẑ_@i + @kd̈_@j·^@iẑ_@i"),
}
# a link's own: i = the link
LINK_LOADS = {
    R_.COM_ACCELERATION: (rf"{_DW}\times{{}}^{{@i}}P_{{C_{{@i}}}} + {_W}\times({_W}\times{{}}^{{@i}}P_{{C_{{@i}}}})"
                          r" + {}^{@i}\dot v_{@i}",
                          "^@iω̇_@i × ^@iP_C_@i + ^@iω_@i × (^@iω_@i × ^@iP_C_@i) + ^@iv̇_@i"),
    R_.INERTIAL_FORCE: (r"m_{@i}\,{}^{@i}\dot v_{C_{@i}}", "m_@i·^@iv̇_C_@i"),
    R_.WEIGHT: (r"m_{@i}\,{}^{@i}g", "m_@i·^@ig"),
    R_.INERTIAL_MOMENT: (rf"{{}}^{{C_{{@i}}}}I_{{@i}}\,{_DW} + {_W}\times{{}}^{{C_{{@i}}}}I_{{@i}}\,{_W}",
                         "^C_@iI_@i·^@iω̇_@i + ^@iω_@i × ^C_@iI_@i·^@iω_@i"),
}
# inward: i = the frame, j = i + 1
BALANCES = {
    R_.FORCE_BALANCE_P: (r"{}^{@i}_{@j}R\,{}^{@j}f_{@j} + {}^{@i}F_{@i}", "^@i_@jR·^@jf_@j + ^@iF_@i"),
    R_.MOMENT_BALANCE_P: (r"{}^{@i}N_{@i} + {}^{@i}_{@j}R\,{}^{@j}n_{@j} + {}^{@i}P_{C_{@i}}\times{}^{@i}F_{@i}"
                          r" + {}^{@i}P_{@j}\times{}^{@i}_{@j}R\,{}^{@j}f_{@j}",
                          "^@iN_@i + ^@i_@jR·^@jn_@j + ^@iP_C_@i × ^@iF_@i + ^@iP_@j × ^@i_@jR·^@jf_@j"),
    R_.WEIGHT_FORCE_P: (r"{}^{@i}_{@j}R\,{}^{@j}f_{@j} - {}^{@i}W_{@i}", "^@i_@jR·^@jf_@j - ^@iW_@i"),
    R_.WEIGHT_MOMENT_P: (r"{}^{@i}_{@j}R\,{}^{@j}n_{@j} + {}^{@i}P_{@j}\times{}^{@i}_{@j}R\,{}^{@j}f_{@j}"
                         r" - {}^{@i}P_{C_{@i}}\times{}^{@i}W_{@i}",
                         "^@i_@jR·^@jn_@j + ^@iP_@j × ^@i_@jR·^@jf_@j - ^@iP_C_@i × ^@iW_@i"),
    R_.WEIGHT_FORCE_U: (r"{}^{@i}_{@j}R\,({}^{@j}f_{@j} - {}^{@j}W_{@j})", "^@i_@jR·(^@jf_@j - ^@jW_@j)"),
    R_.WEIGHT_MOMENT_U: (r"{}^{@i}_{@j}R\,({}^{@j}n_{@j} - {}^{@j}P_{C_{@j}}\times{}^{@j}W_{@j}) + {}^{@i}u_{@j}\times{}^{@i}f_{@i}",
                         "^@i_@jR·(^@jn_@j - ^@jP_C_@j × ^@jW_@j) + ^@iu_@j × ^@if_@i"),
    R_.FORCE_BALANCE_U: (r"{}^{@i}_{@j}R\,({}^{@j}f_{@j} + {}^{@j}F_{@j})", "^@i_@jR·(^@jf_@j + ^@jF_@j)"),
    R_.MOMENT_BALANCE_U: (r"{}^{@i}_{@j}R\,({}^{@j}n_{@j} + {}^{@j}N_{@j} + {}^{@j}P_{C_{@j}}\times{}^{@j}F_{@j})"
                          r" + {}^{@i}u_{@j}\times{}^{@i}f_{@i}",
                          "^@i_@jR·(^@jn_@j + ^@jN_@j + ^@jP_C_@j × ^@jF_@j) + ^@iu_@j × ^@if_@i"),
}


def _acceleration(step: Step, ctx) -> Formula:
    j = step.of
    return _equation(step, _fill(ACCELERATIONS[step.recursion], j - 1, j, ctx.robot.link(j).rate_scale))


def _lever_acceleration(step: Step, ctx) -> Formula:
    r"""${}^i\dot v_j = {}^i\dot v_i + {}^i\dot\omega_j\times{}^iu_j + {}^i\omega_j\times({}^i\omega_j\times{}^iu_j)$,
    with the inputs' own labels (link j's in frame i; link i's for a fixed row)."""
    dv, dw, w = (label(ctx.input(step, k)) for k in range(3))
    u = in_frame("u", step.frame, step.of)
    return _equation(step, Formula(rf"{dv.latex} + {dw.latex}\times{u.latex} + {w.latex}\times({w.latex}\times{u.latex})",
                                   f"{dv.text} + {dw.text} × {u.text} + {w.text} × ({w.text} × {u.text})"))


def _link_load(step: Step, ctx) -> Formula:
    return _equation(step, _fill(LINK_LOADS[step.recursion], step.of, step.of))


def _balance(step: Step, ctx) -> Formula:
    return _equation(step, _fill(BALANCES[step.recursion], step.frame, step.frame + 1))


def _joint_drive(step: Step, ctx) -> Formula:
    link = ctx.robot.link(step.of)
    a, j = link.axis_frame, link.index
    q, letter = ("n", r"\theta") if link.joint is Joint.REVOLUTE else ("f", "d")
    k_tex, k_txt = coefficient(link.rate_scale)
    t = "θ" if link.joint is Joint.REVOLUTE else "d"
    return _equation(step, Formula(
        rf"{k_tex}{{}}^{{{a}}}{q}_{{{a}}}\cdot{{}}^{{{a}}}\hat z_{{{a}}} + G_{{{j}}}^2I_{{m{j}}}\,\ddot {letter}_{{{j}}}"
        rf" + B_{{{j}}}\,\dot {letter}_{{{j}}} + T_{{c{j}}}\operatorname{{sgn}}\dot {letter}_{{{j}}}",
        f"{k_txt}{in_frame(q, a).text} · ẑ + G{sub(j)}²·I_m{sub(j)}·{t}̈{sub(j)} + B{sub(j)}·{t}̇{sub(j)}"
        f" + T_c{sub(j)}·sgn {t}̇{sub(j)}"))


# --- transforms and the Jacobian ---------------------------------------------------------------------

def _product(step: Step, ctx) -> Formula:
    factors = [pair("T", a, b) for a, b in zip(step.chain, step.chain[1:])]
    return Formula(r"\,".join(f.latex for f in factors) or "I", "·".join(f.text for f in factors) or "I")


def _translation(step: Step, ctx) -> Formula:
    """${}^0p = {}^0P_e$: the end point is the origin of the end frame (the last column of ${}^0_eT$)."""
    T = ctx.input(step, 0)
    P = in_frame("P", *T.of)
    return _equation(step, P)


def _axis_offset(robot) -> int | None:
    """How far each joint's axis frame lies from its own number (0: modified DH, -1: standard), if alike."""
    offsets = {link.axis_frame - link.index for link in robot.joints}
    return offsets.pop() if len(offsets) == 1 else None


def _axis_index(offset: int | None, j: str) -> str:
    return "a_" + j if offset is None else j if offset == 0 else f"{j}{offset:+d}"


def _axes(step: Step, ctx) -> Formula:
    joints = ctx.robot.joints
    z = [rf"{{}}^{{0}}\hat z_{{{link.axis_frame}}}" for link in (joints[0], joints[-1])]
    if all(link.rate_scale == 1 for link in ctx.robot.joints):
        return Formula(rf"({z[0]}\;\cdots\;{z[1]})",
                       "the axes ⁰ẑ of the revolute joints before the end point, 0 for the others")
    return Formula(rf"(k_1\,{z[0]}\;\cdots\;k_n\,{z[1]})",
                   "the axes k·⁰ẑ of the revolute joints before the end point (k: the rate scale "
                   "of a field k·q + c), 0 for the others")


def _joint_loads(step: Step, ctx) -> Formula:
    r"""$\tau_j$ from the propagated moments, each about the z axis of joint j's own frame."""
    a = _axis_index(_axis_offset(ctx.robot), "j")
    return Formula(rf"\tau_j = {{}}^{{{a}}}n_{{{a}}}\cdot{{}}^{{{a}}}\hat z_{{{a}}}",
                   f"τ_j = n·ẑ in frame {a} (f·ẑ prismatic)")


def _block(step: Step, ctx) -> Formula:
    source = ctx.input(step, 0)
    R, J = pair("R", step.frame, source.frame), label(source)
    return Formula(rf"{R.latex}\,{J.latex}", f"{R.text}·{J.text}")


def _end_twist(step: Step, ctx) -> Formula:
    m, e = step.frame, step.of
    if m != e:
        return Formula(rf"{{}}^{{{m}}}_{{{e}}}R \text{{ applied to }} {{}}^{{{e}}}v_{{{e}}}, {{}}^{{{e}}}\omega_{{{e}}}",
                       f"the end twist in frame {m}")
    v, w = in_frame("v", e), in_frame("omega", e)
    return Formula(rf"\begin{{pmatrix}}{v.latex}\\{w.latex}\end{{pmatrix}}", f"({v.text}, {w.text})")


def _wrench_part(step: Step, ctx) -> Formula:
    e, m = step.frame, ctx.input(step, 0).frame
    if e != m:
        return Formula(rf"{{}}^{{{e}}}_{{{m}}}R\,(F_1, F_2, F_3)^T,\; {{}}^{{{e}}}_{{{m}}}R\,(N_1, N_2, N_3)^T",
                       f"the wrench turned from frame {m} into frame {e}")
    return Formula(r"(F_1, F_2, F_3)^T,\; (N_1, N_2, N_3)^T", f"the wrench {sup(e)}F at the end point")


def _rows(step: Step, ctx) -> Formula:
    rows = ", ".join(ROW_LATEX[r] for r in step.components)
    return Formula(rf"\text{{rows }} {rows} \text{{ of }} {{}}^{{{step.frame}}}J",
                   f"rows {', '.join(step.components)} of {sup(step.frame)}J")


def _measure(step: Step, ctx) -> Formula | None:
    """The rank measure as the product of its factors (the coefficient 1 is not written)."""
    if not hasattr(step.factored, "factors"):
        return None
    product = step.factored.expression
    own = label(step)
    return Formula(f"{own.latex} = {latex(product, ctx.robot)}", f"{own.text} = {text(product, ctx.robot)}")


def _condition(step: Step, ctx) -> Formula:
    item = ctx.derivation.result.singularities[step.of - 1]
    if item.fixed:
        (q, v), = item.fixed
        return Formula(f"{latex(q)} = {latex(v)}", f"{text(q)} = {text(v)}")
    return Formula(f"{latex(item.factor, ctx.robot)} = 0", f"{text(item.factor, ctx.robot)} = 0")


def _damped(step: Step, ctx) -> Formula:
    lam = float(step.operand("damping")[0, 0])
    return Formula(rf"\dot q = J^T(JJ^T + \lambda^2 I)^{{-1}}\dot y,\ \lambda = {lam:.3g}",
                   f"q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ẏ, λ = {lam:.3g}")


def _fixed(latex_: str, text_: str) -> Callable:
    return lambda step, ctx: Formula(latex_, text_)


FORMULAS: dict[Recursion, Callable] = {
    R_.LINK_TRANSFORM_STANDARD: lambda s, c: Formula(link_transform(c.robot.convention),
                                                     f"row {s.of[1]} of the DH table"),
    R_.TRANSFORM_PRODUCT: _product, R_.TRANSLATION: _translation,
    R_.TRANSPOSE: lambda s, c: Formula(rf"({pair('R', 0, s.frame).latex})^T", f"({pair('R', 0, s.frame).text})ᵀ"),
    R_.ROTATE: _rotate, R_.MOMENT_U: _moment, R_.MOMENT_P: _moment, R_.TOOL_MOMENT: _tool_moment,
    R_.JOINT_TORQUE: _joint_load, R_.JOINT_FORCE: _joint_load,
    R_.NO_LOAD: lambda s, c: _equation(s, Formula("0", "0")),
    R_.LEVER_U: _lever, **{r: _outward for r in OUTWARD},
    R_.END_TWIST: _end_twist, R_.WRENCH_FORCE: _wrench_part, R_.WRENCH_MOMENT: _wrench_part,
    R_.JACOBIAN_OF_TWIST: _fixed(r"J_{rj} = \partial\,\dot y_r / \partial \dot q_j",
                                 "J[r, j] = coefficient of q̇_j in row r"),
    R_.JOINT_LOADS: _joint_loads,
    R_.JACOBIAN_OF_TORQUES: _fixed(r"\tau = J^T \mathcal{F} \;\Rightarrow\; J^T_{jr} = \partial\tau_j/\partial\mathcal{F}_r",
                                   "τ = Jᵀ·F  ⇒  Jᵀ[j, r] = ∂τ_j/∂F_r"),
    R_.POSITION_DERIVATIVE: _fixed(r"\partial\,{}^{0}p / \partial q", "∂⁰p/∂q"),
    R_.JOINT_AXES: _axes, R_.ROTATE_BLOCK: _block,
    R_.STACK_BLOCKS: lambda s, c: Formula(rf"\begin{{pmatrix}}{{}}^{{{s.frame}}}J_v\\{{}}^{{{s.frame}}}J_\omega\end{{pmatrix}}",
                                          f"({sup(s.frame)}J_v; {sup(s.frame)}J_ω)"),
    R_.SELECT_ROWS: _rows, R_.DET: _measure, R_.DET_JTJ: _measure, R_.DET_JJT: _measure,
    R_.LOST_DIRECTION: _condition,
    R_.INVERSE: _fixed(r"J^{-1} = \frac{1}{\det J}\operatorname{adj}J", "J⁻¹ = adj J / det J"),
    R_.INVERSE_RATES: _fixed(r"\dot q = J^{-1}\dot y", "q̇ = J⁻¹·ẏ"),
    R_.LEAST_SQUARES: _fixed(r"\dot q = (J^TJ)^{-1}J^T\dot y", "q̇ = (JᵀJ)⁻¹Jᵀ·ẏ"),
    R_.MINIMUM_NORM: _fixed(r"\dot q = J^T(JJ^T)^{-1}\dot y", "q̇ = Jᵀ(JJᵀ)⁻¹·ẏ"),
    R_.DAMPED_LEAST_SQUARES: _damped,
    **{r: _acceleration for r in ACCELERATIONS}, R_.LEVER_ACCELERATION: _lever_acceleration,
    **{r: _link_load for r in LINK_LOADS}, **{r: _balance for r in BALANCES}, R_.JOINT_DRIVE: _joint_drive,
    R_.MASS_MATRIX: _fixed(r"M_{kj} = \partial\tau_k / \partial\ddot q_j", "M[k, j] = ∂τ_k/∂q̈_j"),
    R_.GRAVITY_TORQUES: _fixed(r"g(q) = \tau\,\big|_{\dot q = 0,\ \ddot q = 0}", "g(q) = τ at q̇ = 0, q̈ = 0"),
    R_.CHRISTOFFEL: _fixed(r"C_{kj} = \sum_i \tfrac{1}{2}\Big(\frac{\partial M_{kj}}{\partial q_i} + "
                           r"\frac{\partial M_{ki}}{\partial q_j} - \frac{\partial M_{ij}}{\partial q_k}\Big)\dot q_i",
                           "C[k, j] = Σᵢ ½(∂M_kj/∂qᵢ + ∂M_ki/∂q_j − ∂M_ij/∂q_k)·q̇ᵢ"),
    R_.FORWARD_DYNAMICS: lambda s, c: (Formula(r"\ddot q = M^{-1}(\tau - C\dot q - g - \tau_f)", "q̈ = M⁻¹(τ − C·q̇ − g − τ_f)")
                                       if any(s.operand("friction")) else
                                       Formula(r"\ddot q = M^{-1}(\tau - C\dot q - g)", "q̈ = M⁻¹(τ − C·q̇ − g)")),
}
FORMULAS[R_.LINK_TRANSFORM_MODIFIED] = FORMULAS[R_.LINK_TRANSFORM_STANDARD]
SILENT = (R_.STACK, R_.SAME, R_.Z_COMPONENT, R_.END_VELOCITY)   # bookkeeping: nothing to write
STATED = (R_.LOST_DIRECTION, R_.INVERSE_RATES, R_.LEAST_SQUARES, R_.MINIMUM_NORM, R_.DAMPED_LEAST_SQUARES,
          R_.MASS_MATRIX, R_.GRAVITY_TORQUES, R_.CHRISTOFFEL, R_.FORWARD_DYNAMICS)


class _Context:
    """What a formula may read besides its step: the robot, and the steps it was computed from."""

    def __init__(self, derivation) -> None:
        self.derivation, self.robot = derivation, derivation.robot
        self._steps = {s.name: s for s in derivation.steps}   # the last step of each name

    def input(self, step: Step, k: int) -> Step:
        return self._steps[step.inputs[k]]


def formula(step: Step, derivation, *, result: bool = False) -> Formula | None:
    """The formula ``step`` applied, written out; None when there is nothing to write (a result
    other than a singular set's condition or the joint rates' formula, bookkeeping steps)."""
    if result and step.recursion not in STATED:
        return None
    if step.recursion is None:
        return None if result else _given(step, None)
    if step.recursion in SILENT:
        return None
    return FORMULAS[step.recursion](step, _Context(derivation))
