r"""The formulas a derivation applies, by name: one identifier per textbook formula.

A step of a derivation records which formula gave it (:class:`Recursion`), the names of
the steps it read and the constants it used, never the formula's text.  The kinematics
implements the recursions (:mod:`kinsolve.kinematics.recursions`, one pure function each),
the notation layer writes every identifier in the lecture's notation
(:mod:`kinsolve.present.formulas`), and each DH convention names the ones it uses
(:attr:`kinsolve.model.robot.Convention.recursions`): where the standard and the modified
convention write a formula differently, they are different identifiers.
"""
from __future__ import annotations

from enum import Enum


class Identifier(str, Enum):
    """An enumeration of names: each member is its stable name (in JSON, in files), also as ``str()``."""

    def __str__(self) -> str:
        return self.value


class Recursion(Identifier):
    """The identifier of a formula (the value is its stable name in JSON)."""

    # -- transforms ------------------------------------------------------------------------------
    LINK_TRANSFORM_STANDARD = "link_transform_standard"   # R_z(θ) T_z(d) T_x(a) R_x(α)
    LINK_TRANSFORM_MODIFIED = "link_transform_modified"   # R_x(α) T_x(a) R_z(θ) T_z(d)
    TRANSFORM_PRODUCT = "transform_product"               # ⁰T_e = ⁰T₁ ¹T₂ … ᵏT_e
    TRANSLATION = "translation"                            # p: the translation of a transform
    TRANSPOSE = "transpose"                                # ᵐ₀R = (⁰ₘR)ᵀ
    # -- statics: inward --------------------------------------------------------------------------
    ROTATE = "rotate"                                      # ⁱx = ⁱⱼR ʲx (forces; velocities turned)
    MOMENT_U = "moment_u"                                  # ⁱnᵢ = ⁱⱼR ʲnⱼ + ⁱuⱼ × ⁱfᵢ (standard)
    MOMENT_P = "moment_p"                                  # ⁱnᵢ = ⁱⱼR ʲnⱼ + ⁱPⱼ × ⁱfᵢ (modified)
    JOINT_TORQUE = "joint_torque"                          # τⱼ = k ᵃnₐ·ẑ (revolute)
    JOINT_FORCE = "joint_force"                            # τⱼ = k ᵃfₐ·ẑ (prismatic)
    NO_LOAD = "no_load"                                    # τⱼ = 0 (a joint beyond the wrench)
    JOINT_LOADS = "joint_loads"                            # τ from the wrenches of every axis frame
    STACK = "stack"                                        # a vector of scalar steps (τ from τⱼ)
    TOOL_MOMENT = "tool_moment"                            # ᵏnₖ = ᵏ_wR (ʷn_w - ʷPₖ × ʷf_w)
    Z_COMPONENT = "z_component"                            # the z entry of a vector
    SAME = "same"                                          # a result that is an earlier step
    # -- velocities: outward ----------------------------------------------------------------------
    ANGULAR_RATE = "angular_rate"                          # ⁱωⱼ = ⁱωᵢ + kθ̇ⱼ ⁱẑᵢ (standard, in frame i)
    LEVER_U = "lever_u"                                    # ⁱvⱼ = ⁱvᵢ + ⁱω × ⁱuⱼ (standard, in frame i)
    LEVER_U_SLIDE = "lever_u_slide"                        # … + kḋⱼ ⁱẑᵢ (standard, prismatic)
    ROTATE_RATE = "rotate_rate"                            # ʲωⱼ = ʲᵢR ⁱωᵢ + kθ̇ⱼ ẑ (modified)
    ROTATE_LEVER = "rotate_lever"                          # ʲvⱼ = ʲᵢR (ⁱvᵢ + ⁱωᵢ × ⁱPⱼ) (modified)
    ROTATE_LEVER_SLIDE = "rotate_lever_slide"              # … + kḋⱼ ẑ (modified, prismatic)
    END_VELOCITY = "end_velocity"                          # ᵐv = ᵐₖR (ᵏvₖ + ᵏωₖ × ᵏP) at the end point
    # -- dynamics: Newton–Euler, outward then inward ---------------------------------------------
    ROTATE_ANGULAR_ACCELERATION = "rotate_angular_acceleration"   # ʲω̇ⱼ = ʲᵢR ⁱω̇ᵢ + ʲᵢR ⁱωᵢ × kθ̇ⱼ ẑ + kθ̈ⱼ ẑ (modified)
    ANGULAR_ACCELERATION = "angular_acceleration"         # ⁱω̇ⱼ = ⁱω̇ᵢ + ⁱωᵢ × kθ̇ⱼ ⁱẑᵢ + kθ̈ⱼ ⁱẑᵢ (standard, in frame i)
    ROTATE_LEVER_ACCELERATION = "rotate_lever_acceleration"   # ʲv̇ⱼ = ʲᵢR (ⁱω̇ᵢ × ⁱPⱼ + ⁱωᵢ × (ⁱωᵢ × ⁱPⱼ) + ⁱv̇ᵢ)
    ROTATE_LEVER_ACCELERATION_SLIDE = "rotate_lever_acceleration_slide"   # … + 2ʲωⱼ × kḋⱼẑ + kd̈ⱼẑ (modified)
    LEVER_ACCELERATION = "lever_acceleration"             # ⁱv̇ⱼ = ⁱv̇ᵢ + ⁱω̇ⱼ × ⁱuⱼ + ⁱωⱼ × (ⁱωⱼ × ⁱuⱼ) (standard)
    LEVER_ACCELERATION_SLIDE = "lever_acceleration_slide"   # … + 2ⁱωᵢ × kḋⱼ ⁱẑᵢ + kd̈ⱼ ⁱẑᵢ (standard, prismatic)
    COM_ACCELERATION = "com_acceleration"                 # ⁱv̇_Cᵢ = ⁱω̇ᵢ × ⁱP_Cᵢ + ⁱωᵢ × (ⁱωᵢ × ⁱP_Cᵢ) + ⁱv̇ᵢ
    INERTIAL_FORCE = "inertial_force"                     # ⁱFᵢ = mᵢ ⁱv̇_Cᵢ
    INERTIAL_MOMENT = "inertial_moment"                   # ⁱNᵢ = ᶜⁱIᵢ ⁱω̇ᵢ + ⁱωᵢ × ᶜⁱIᵢ ⁱωᵢ
    FORCE_BALANCE_P = "force_balance_p"                   # ⁱfᵢ = ⁱᵢ₊₁R ⁱ⁺¹fᵢ₊₁ + ⁱFᵢ (modified)
    MOMENT_BALANCE_P = "moment_balance_p"                 # ⁱnᵢ = ⁱNᵢ + ⁱᵢ₊₁R ⁱ⁺¹nᵢ₊₁ + ⁱP_Cᵢ × ⁱFᵢ + ⁱPᵢ₊₁ × ⁱᵢ₊₁R ⁱ⁺¹fᵢ₊₁
    FORCE_BALANCE_U = "force_balance_u"                   # ⁱfᵢ = ⁱᵢ₊₁R (ⁱ⁺¹fᵢ₊₁ + ⁱ⁺¹Fᵢ₊₁) (standard)
    MOMENT_BALANCE_U = "moment_balance_u"                 # ⁱnᵢ = ⁱᵢ₊₁R (ⁱ⁺¹nᵢ₊₁ + ⁱ⁺¹Nᵢ₊₁ + ⁱ⁺¹P_C × ⁱ⁺¹Fᵢ₊₁) + ⁱuᵢ₊₁ × ⁱfᵢ
    WEIGHT = "weight"                                     # ⁱWᵢ = mᵢ ⁱg (statics with gravity)
    WEIGHT_FORCE_P = "weight_force_p"                     # ⁱfᵢ = ⁱᵢ₊₁R ⁱ⁺¹fᵢ₊₁ − ⁱWᵢ (modified)
    WEIGHT_MOMENT_P = "weight_moment_p"                   # ⁱnᵢ = ⁱᵢ₊₁R ⁱ⁺¹nᵢ₊₁ + ⁱPᵢ₊₁ × ⁱᵢ₊₁R ⁱ⁺¹fᵢ₊₁ − ⁱP_Cᵢ × ⁱWᵢ
    WEIGHT_FORCE_U = "weight_force_u"                     # ⁱfᵢ = ⁱᵢ₊₁R (ⁱ⁺¹fᵢ₊₁ − ⁱ⁺¹Wᵢ₊₁) (standard)
    WEIGHT_MOMENT_U = "weight_moment_u"                   # ⁱnᵢ = ⁱᵢ₊₁R (ⁱ⁺¹nᵢ₊₁ − ⁱ⁺¹P_C × ⁱ⁺¹Wᵢ₊₁) + ⁱuᵢ₊₁ × ⁱfᵢ
    JOINT_DRIVE = "joint_drive"                           # τⱼ = k ᵃnₐ·ẑ + G²I_m q̈ⱼ + B q̇ⱼ + T_c sign q̇ⱼ
    # -- the equations of motion ------------------------------------------------------------------
    MASS_MATRIX = "mass_matrix"                            # M_kj = ∂τ_k/∂q̈_j
    GRAVITY_TORQUES = "gravity_torques"                    # g = τ at q̇ = 0, q̈ = 0
    CHRISTOFFEL = "christoffel"                            # C_kj = Σᵢ ½(∂M_kj/∂qᵢ + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇ᵢ
    FORWARD_DYNAMICS = "forward_dynamics"                  # q̈ = M⁻¹(τ − Cq̇ − g − τ_f)
    # -- the Jacobian -----------------------------------------------------------------------------
    END_TWIST = "end_twist"                                # (ᵉvₑ; ᵉωₑ), turned into frame m
    JACOBIAN_OF_TWIST = "jacobian_of_twist"                # J_rj = ∂ẏ_r/∂q̇_j
    WRENCH_FORCE = "wrench_force"                          # ᵉfₑ = ᵉₘR (F₁, F₂, F₃)
    WRENCH_MOMENT = "wrench_moment"                        # ᵉnₑ = ᵉₘR (N₁, N₂, N₃)
    JACOBIAN_OF_TORQUES = "jacobian_of_torques"            # τ = JᵀF ⇒ Jᵀ_jr = ∂τⱼ/∂F_r
    POSITION_DERIVATIVE = "position_derivative"            # ⁰J_v = ∂⁰p/∂q
    JOINT_AXES = "joint_axes"                              # ⁰J_ω = (k ⁰ẑ_a …)
    ROTATE_BLOCK = "rotate_block"                          # ᵐJ_v = ᵐ₀R ⁰J_v
    STACK_BLOCKS = "stack_blocks"                          # J = (J_v; J_ω)
    # -- singularities and inverse ----------------------------------------------------------------
    SELECT_ROWS = "select_rows"                            # rows vx, vy of ᵐJ
    DET = "det"                                            # det J (square)
    DET_JTJ = "det_jtj"                                    # det(JᵀJ) (tall)
    DET_JJT = "det_jjt"                                    # det(JJᵀ) (wide)
    LOST_DIRECTION = "lost_direction"                      # a null vector of Jᵀ where J loses rank
    INVERSE = "inverse"                                    # J⁻¹ = adj J / det J
    INVERSE_RATES = "inverse_rates"                        # q̇ = J⁻¹ẏ
    LEAST_SQUARES = "least_squares"                        # q̇ = (JᵀJ)⁻¹Jᵀẏ
    MINIMUM_NORM = "minimum_norm"                          # q̇ = Jᵀ(JJᵀ)⁻¹ẏ
    DAMPED_LEAST_SQUARES = "damped_least_squares"          # q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ẏ
