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

# the API's names, and one function per registered task: kinsolve.api.__all__, read when asked for
INTERNAL = ("derive", "derive_files", "task_function")


def __getattr__(name: str):
    """The API's names, from :mod:`kinsolve.api` on first use (a task of the registry too)."""
    import importlib
    if name.startswith("__") and name != "__all__":
        raise AttributeError(name)
    api = importlib.import_module("kinsolve.api")
    try:
        value = getattr(api, name)
    except AttributeError:
        raise AttributeError(f"module 'kinsolve' has no attribute {name!r}") from None
    if name == "__all__":                      # the public names: not the command line's own ways in
        return [n for n in value if n not in INTERNAL]
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__getattr__("__all__")))
