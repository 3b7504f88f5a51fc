"""Random arms: both conventions, revolute, prismatic and fixed rows, negative and scaled joint
fields, a tool on any frame. The three Jacobian methods agree exactly, J equals finite differences
of an independent forward kinematics, and the joint torques equal Jᵀ𝓕 for a wrench at the tool."""
import numpy as np
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kinsolve.model.problem import Tool, Wrench
from kinsolve.symbolic.normal import is_zero
from kinsolve.solvers.jacobian import solve_jacobian
from kinsolve.solvers.statics import solve_statics
from kinsolve.solvers.registry import make_problem
from tests.conftest import float_rows, numeric_frames, numeric_jacobian, robot_from

pi = sympy.pi
tenths = st.integers(-10, 10).map(lambda k: sympy.Rational(k, 10))
row = st.tuples(st.sampled_from(["revolute", "revolute", "prismatic", "fixed"]),
                st.sampled_from([0, pi / 2, -pi / 4]),                     # theta offset (or value)
                tenths, tenths,                                            # d, a
                st.sampled_from([0, pi / 2, -pi / 2, pi, pi / 4]),         # alpha
                st.sampled_from([1, -1, 2, -2]))                           # the joint field's k


@st.composite
def arms(draw):
    rows = draw(st.lists(row, min_size=1, max_size=4).filter(lambda rs: any(r[0] != "fixed" for r in rs)))
    n = len(rows)
    tool = draw(st.none() | st.builds(lambda k, p, turn: (k, p, turn), st.integers(0, n),
                                      st.lists(tenths, min_size=3, max_size=3), st.booleans()))
    return (draw(st.sampled_from(["standard", "modified"])), rows, tool, draw(st.integers(0, n)),
            draw(st.integers(0, 2 ** 32 - 1)))


@settings(max_examples=25, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(arms())
def test_methods_agree_match_the_kinematics_and_torques_are_jacobian_transpose_times_wrench(arm):
    convention, spec, tool_spec, frame, seed = arm
    rows = [r[:5] for r in spec]
    scales = [r[5] if r[0] != "fixed" else 1 for r in spec]
    robot = robot_from(rows, convention, scales=scales)
    tool = None
    if tool_spec is not None:
        k, position, turn = tool_spec
        rotation = sympy.ImmutableMatrix(sympy.rot_axis1(pi / 2)).T if turn else sympy.ImmutableMatrix.eye(3)
        tool = Tool(k, sympy.ImmutableMatrix(position), rotation)
    d = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=frame, tool=tool))
    assert not d.failures, d.failures
    J = d.quantity("J").expression

    rng = np.random.default_rng(seed)
    q = rng.uniform(-3, 3, len(robot.joints))
    subs = dict(zip(robot.joint_variables, q))
    end = tool.frame if tool else robot.n
    point = [float(x) for x in tool.position] if tool else None
    frames = numeric_frames(float_rows(rows), convention, q, scales)
    reference = numeric_jacobian(float_rows(rows), convention, q, frame=end, scales=scales, point=point)
    R_m = frames[frame][:3, :3]
    numeric = np.array(J.xreplace(subs).evalf(), dtype=float)
    np.testing.assert_allclose(numeric, np.vstack([R_m.T @ reference[:3], R_m.T @ reference[3:]]), atol=1e-6)

    # a wrench at the end point, in the tool's axes, moved to frame `end` for the statics task
    f_t = sympy.Matrix([sympy.Rational(int(x), 4) for x in rng.integers(-8, 9, 3)])
    n_t = sympy.Matrix([sympy.Rational(int(x), 4) for x in rng.integers(-8, 9, 3)])
    R_t = tool.rotation if tool else sympy.eye(3)
    P = tool.position if tool else sympy.zeros(3, 1)
    f_k = R_t * f_t
    wrench = Wrench(end, sympy.ImmutableMatrix(f_k), sympy.ImmutableMatrix(R_t * n_t + P.cross(f_k)))
    tau = solve_statics(make_problem("t", "t.yaml", robot, "statics", wrench=wrench)).quantity("tau").expression
    R0 = frames[end][:3, :3] @ np.array(R_t, dtype=float)
    F0 = np.r_[R0 @ np.array(f_t, dtype=float).ravel(), R0 @ np.array(n_t, dtype=float).ravel()]
    np.testing.assert_allclose(np.array(tau.xreplace(subs).evalf(), dtype=float).ravel(), reference.T @ F0, atol=1e-6)
    # and exactly: tau = (mJ)^T mF for the same wrench expressed in frame m
    R_mt = robot.rotation(frame, end) * R_t
    F_m = sympy.Matrix(R_mt * f_t).col_join(sympy.Matrix(R_mt * n_t))
    assert all(is_zero(x) for x in (sympy.Matrix(J).T * F_m - sympy.Matrix(tau)))
