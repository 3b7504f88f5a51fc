"""kinsolve: step-by-step solutions of serial-manipulator kinematics exercises.

The data flows one way: YAML files are loaded into a validated model
(:class:`kinsolve.model.robot.Robot`, :class:`kinsolve.model.problem.Problem`), a solver
turns the model into a :class:`kinsolve.derivation.Derivation`, and renderers
show the derivation (terminal, JSON).  Nothing flows back.
"""

__version__ = "0.1.0"
