"""What a step is and what a note says, as identifiers: the notation layer words them.

:class:`Quantity` names the physical quantity of a step (the letter of its label), and a
:class:`Note` carries a coded remark with its data (joint numbers, numbers, expressions),
never its wording.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..model.formulas import Identifier


class Quantity(Identifier):
    """The quantity a step holds; with its frame(s) this is its label (${}^3f_3$, ${}^0_4T$)."""

    F = "f"                       # force, ⁱfᵢ
    N = "n"                       # moment, ⁱnᵢ
    F_Z = "f_z"                   # the z component of a force, ᵏf_kz
    N_Z = "n_z"                   # the z component of a moment
    TAU = "tau"                   # a joint torque τⱼ, or the vector τ
    OMEGA = "omega"               # angular velocity ⁱωⱼ
    V = "v"                       # linear velocity ⁱvⱼ
    TWIST = "twist"               # (ᵐv; ᵐω)
    WRENCH = "wrench"             # ᵐ𝓕 = (F₁, F₂, F₃, N₁, N₂, N₃)
    T = "T"                       # a homogeneous transform ⁱⱼT
    R = "R"                       # a rotation ⁱⱼR
    P = "P"                       # the origin of a frame, ⁰Pₙ
    POINT = "p"                   # the end point in the base, ⁰p
    J = "J"                       # a Jacobian ᵐJ (on selected rows when its step has components)
    J_V = "J_v"                   # the linear block ᵐJ_v
    J_W = "J_w"                   # the angular block ᵐJ_ω
    DET = "det"                   # a rank measure: det J, det(JᵀJ) or det(JJᵀ) (by its recursion)
    LOST_DIRECTION = "lost"       # the direction a singular configuration loses
    J_INV = "J_inv"               # J⁻¹
    TWIST_RATE = "y_dot"          # a wanted Cartesian velocity ẏ
    JOINT_RATES = "q_dot"         # joint rates q̇
    OMEGA_DOT = "omega_dot"       # angular acceleration ⁱω̇ⱼ
    V_DOT = "v_dot"               # linear acceleration of a frame's origin ⁱv̇ⱼ
    VC_DOT = "vc_dot"             # linear acceleration of a link's centre of mass ⁱv̇_Cᵢ
    F_INERTIAL = "F"              # a link's inertial force ⁱFᵢ = mᵢ ⁱv̇_Cᵢ
    N_INERTIAL = "N"              # a link's inertial moment ⁱNᵢ about its centre of mass
    GRAVITY = "g"                 # the acceleration of gravity in a frame, ⁱg
    WEIGHT = "W"                  # a link's weight ⁱWᵢ = mᵢ ⁱg, at its centre of mass
    MASS_MATRIX = "M"             # the mass (inertia) matrix M(q)
    CORIOLIS = "C"                # the Coriolis and centrifugal matrix C(q, q̇) (Christoffel's)
    GRAVITY_TORQUES = "g_q"       # the gravity torques g(q)
    JOINT_ACCELERATIONS = "q_ddot"   # joint accelerations q̈ (forward dynamics)


class NoteCode(Identifier):
    """A remark on a step or a derivation; the data each one carries is listed beside it."""

    BEYOND_WRENCH = "beyond_wrench"            # joint, frame: the joint carries no load
    TOOL_FORCE_Z = "tool_force_z"              # the force along the tool's z axis
    TOOL_MOMENT_Z = "tool_moment_z"            # the moment about the tool's z axis
    ROW_SELECTION = "row_selection"            # dropped, chosen (rows), count, joints, measure_frame, frame
    METHODS_AGREE = "methods_agree"            # methods
    METHODS_DISAGREE = "methods_disagree"      # method, reference, cells: ((row, joint), ...)
    PARAMETER_SINGULAR = "parameter_singular"  # factor: J is singular whenever it vanishes
    NO_SINGULARITY = "no_singularity"          # no configuration makes the rows lose rank
    SYMBOLS_IN_J = "symbols_in_j"              # the configuration leaves symbols in J
    NEAR_SINGULAR = "near_singular"            # sigma_min, threshold
    INVERSE_REFUSED = "inverse_refused"        # singular (bool), sigma_min, sigma_max, damping
    NULL_SPACE = "null_space"                  # count: joint motions that leave the end point still
    NEEDS_VALUES = "needs_values"              # the numeric solution needs a configuration and values
    NOT_SIMPLIFIED = "not_simplified"          # count, seconds: expressions left as derived
    SYMBOLIC_TOO_LARGE = "symbolic_too_large"  # recursion (the measure, or INVERSE), joints, seconds:
                                               # generic constant angles; solved numerically instead
    IN_INTERMEDIATES = "in_intermediates"      # recursion (the measure, or INVERSE), joints: J is written
                                               # with intermediates u_k; solved numerically instead
    UNFINISHED = "unfinished"                  # parts ((Unfinished, factor or set number or None), ...),
                                               # recursion (the measure), seconds: done numerically instead
    NEVER_ZERO = "never_zero"                  # factor, joints, bound: no configuration makes it zero
    NO_REAL_SOLUTION = "no_real_solution"      # factor, trig, ratio, value, given: trig = ratio has no real
                                               # solution for the given lengths (|value| > 1)
    REAL_WHERE = "real_where"                  # factor, joint, ratio, values, sets: the closed form holds
                                               # where |ratio| <= 1 (lengths without values)
    ALWAYS_SINGULAR = "always_singular"        # recursion: the rank measure is identically zero
    GRAVITY_AS_ACCELERATION = "gravity_as_acceleration"   # the base accelerates at -g: every link's weight
    INERTIA_INCONSISTENT = "inertia_inconsistent"  # row, reason ('not_psd' | 'triangle'), moments: not a body's
    GRAVITY_LOAD = "gravity_load"              # links: each link's weight m g at its centre of mass, inward
    EOM_ROUTE = "eom_route"                    # M, g from the Newton–Euler τ; C from M by Christoffel symbols
    FRICTION_APART = "friction_apart"          # τ = Mq̈ + Cq̇ + g + τ_f: friction in neither C nor g
    MASS_MATRIX_SYMMETRIC = "mass_matrix_symmetric"   # M = Mᵀ, exactly
    SKEW_SYMMETRIC = "skew_symmetric"          # largest, states: Ṁ − 2C skew-symmetric at random states
    EQUATIONS_MATCH = "equations_match"        # largest, states: Mq̈ + Cq̇ + g + τ_f = the Newton–Euler τ
    MASS_MATRIX_POSITIVE_DEFINITE = "mass_matrix_positive_definite"   # smallest, largest eigenvalue
    MASS_MATRIX_NOT_POSITIVE_DEFINITE = "mass_matrix_not_positive_definite"   # smallest, largest
    EOM_IDENTITY_FAILED = "eom_identity_failed"   # identity (symmetric | skew | match), cells or largest, states


class Unfinished(Identifier):
    """A symbolic part of the singularity analysis that did not finish in its time (its detail)."""

    FACTORS = "factors"            # the factorisation of the rank measure (None): split where it is a product
    CLOSED_FORM = "closed_form"    # the closed-form solution of a factor (the factor): kept as a condition
    DIRECTION = "direction"        # the symbolic lost direction of singular set k (k): numeric instead


@dataclass(frozen=True)
class Note:
    """A coded remark and its data.

    >>> n = Note.of(NoteCode.BEYOND_WRENCH, joint=3, frame=2)
    >>> n["joint"], n.get("missing", 0)
    (3, 0)
    """

    code: NoteCode
    data: tuple[tuple[str, object], ...] = ()

    @classmethod
    def of(cls, code: NoteCode, **data) -> "Note":
        return cls(code, tuple(data.items()))

    def __getitem__(self, key: str):
        return dict(self.data)[key]

    def get(self, key: str, default=None):
        return dict(self.data).get(key, default)
