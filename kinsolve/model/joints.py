r"""Joints and their symbols: what a row's joint does, and the family $q_i$, $\dot q_i$, $\ddot q_i$ of each.

A movable joint has one family of symbols, each a :class:`JointSymbol` that knows its joint
(the row number and the :class:`Joint` type) and its derivative order: 0 the joint variable
($\theta_i$ or $d_i$), 1 its rate ($\dot\theta_i$, $\dot d_i$), 2 its acceleration
($\ddot\theta_i$, $\ddot d_i$).  Its name is the one files write -- ``theta1``, ``dtheta1``,
``ddtheta1``, ``d3``, ``dd3``, ``ddd3``: one ``d`` per derivative -- and it is made from the
three, so two joint symbols are equal exactly when their names are.  Whatever reads an order
(the notation, the random points) reads the attribute, never the name.

A joint symbol never equals a plain ``sympy.Symbol`` of the same name (as a constant angle
never does): the robot is where the family comes from (:mod:`kinsolve.model.robot` adopts a
plain ``theta1`` written in a row's joint field as its joint variable), the file readers look
names up among the robot's symbols, and the random points refuse a plain symbol that is named
like one of the robot's (:mod:`kinsolve.checking.points`).

>>> rate = JointSymbol(1, Joint.REVOLUTE, 1)
>>> rate, rate.joint, rate.joint_type, rate.order, rate.variable
(dtheta1, 1, <Joint.REVOLUTE: 'revolute'>, 1, theta1)
>>> joint_variable(3, "prismatic").derivative(2), rate == sympy.Symbol("dtheta1")
(ddd3, False)
"""
from __future__ import annotations

import re
from functools import lru_cache

import sympy

from .formulas import Identifier


class Joint(Identifier):
    """What a table row's joint does: turns (``theta`` varies), slides (``d`` varies) or nothing."""

    REVOLUTE = "revolute"
    PRISMATIC = "prismatic"
    FIXED = "fixed"

    @property
    def field(self) -> str | None:
        """The row field that holds the joint variable: ``theta``, ``d``, or none for a fixed row."""
        return {Joint.REVOLUTE: "theta", Joint.PRISMATIC: "d"}.get(self)


JOINT_TYPES = tuple(j.value for j in Joint)
ORDERS = (0, 1, 2)                                   # the derivative orders a joint symbol may have
ORDER_WORDS = ("joint variable", "joint rate", "joint acceleration")


class JointSymbol(sympy.Symbol):
    r"""$q_i$, $\dot q_i$ or $\ddot q_i$ of joint ``joint`` (its row number), of type ``joint_type``
    (revolute: $\theta$, prismatic: $d$), derivative ``order`` 0, 1 or 2.

    Symbols of the same joint and order are one object (also after pickling).  To sympy the class
    is called ``Symbol`` (below): sympy orders the terms of a sum and the factors of a product by
    their class's name and then by their content (``Basic.compare``, ``class_key``), and hashes
    the class's name, so that a derivation in joint symbols is ordered, simplified and printed
    exactly as the same derivation in plain symbols.  Python's own name for it stays
    ``JointSymbol`` (``__qualname__``: pickling finds it by that), and equality still compares
    the real classes, so it never equals a plain symbol.
    """

    __slots__ = ("joint", "joint_type", "order")

    def __new__(cls, joint: int, joint_type: Joint | str, order: int = 0) -> "JointSymbol":
        return _joint_symbol(cls, int(joint), Joint(joint_type), int(order))

    def __getnewargs_ex__(self):
        return ((self.joint, self.joint_type.value, self.order), {})

    def derivative(self, order: int) -> "JointSymbol":
        """The same joint's symbol of derivative ``order``."""
        return JointSymbol(self.joint, self.joint_type, order)

    @property
    def variable(self) -> "JointSymbol":
        """The joint variable this symbol is a derivative of (itself for order 0)."""
        return self.derivative(0)


JointSymbol.__name__ = sympy.Symbol.__name__       # see the class's docstring


@lru_cache(maxsize=None)
def _joint_symbol(cls, joint: int, joint_type: Joint, order: int) -> JointSymbol:
    if joint_type.field is None:
        raise ValueError(f"a {joint_type} row has no joint variable")
    if order not in ORDERS:
        raise ValueError(f"a joint symbol has derivative order 0, 1 or 2, not {order}")
    obj = sympy.Symbol.__xnew__(cls, "d" * order + joint_type.field + str(joint))
    obj.joint, obj.joint_type, obj.order = joint, joint_type, order
    return obj


def joint_variable(index: int, joint: Joint | str) -> JointSymbol | None:
    """The variable of joint ``index``: ``theta<i>`` (revolute), ``d<i>`` (prismatic), none (fixed)."""
    if joint not in JOINT_TYPES or Joint(joint).field is None:
        return None
    return JointSymbol(index, joint)


_ANGLE_NAME = re.compile(r"theta\d+")


def is_angle_name(name: str) -> bool:
    """Whether ``name`` is the name kinsolve gives a joint angle (``theta<i>``): no parameter may
    take it.

    >>> is_angle_name("theta12"), is_angle_name("thetas")
    (True, False)
    """
    return bool(_ANGLE_NAME.fullmatch(name))
