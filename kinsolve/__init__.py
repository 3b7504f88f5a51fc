"""kinsolve: step-by-step solutions of serial-manipulator kinematics exercises.

The data flows one way: YAML files are loaded into a validated model
(:class:`kinsolve.model.robot.Robot`, :class:`kinsolve.model.problem.Problem`), a solver
turns the model into a :class:`kinsolve.derivation.Derivation`, and renderers
show the derivation (terminal, JSON, Markdown, HTML).  Nothing flows back.

In Python (``docs/python.md``; the names below come from :mod:`kinsolve.api`, imported when
first used, so that ``import kinsolve`` stays fast)::

    import kinsolve as ks
    d = ks.load("problems/p01.yaml").solve()
    d.result.tau                      # the joint torques, a sympy matrix
    ks.statics(ks.robot("tum_4r"), configuration=[0, "90 deg", "-90 deg", 0],
               wrench={"frame": 4, "force": [0, 6, 0], "moment": [7, 0, 8]})
"""

__version__ = "0.1.0"

# the API, and one function per task of the registry (kinsolve.solvers.registry.TASKS)
__all__ = [
    "Derivation", "Problem", "Result", "Robot", "Sheet", "Step", "Steps",
    "load", "robot", "robot_from_dict", "compile", "from_rtb", "to_rtb", "KinsolveError", "InputError",
    "statics", "fk", "velocity", "jacobian", "singularity", "inverse",
]


def __getattr__(name: str):
    """The API's names, from :mod:`kinsolve.api` on first use (a task of the registry too)."""
    if name.startswith("__"):
        raise AttributeError(name)
    import importlib
    api = importlib.import_module("kinsolve.api")
    try:
        value = getattr(api, name)
    except AttributeError:
        raise AttributeError(f"module 'kinsolve' has no attribute {name!r}") from None
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
