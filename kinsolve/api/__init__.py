"""kinsolve in Python: load or build a problem, solve it, read its steps and result, show it.

The Python face of the pipeline the command line runs (it is a thin layer over this package):

- :func:`load` a problem file -> a :class:`Problem` (a :class:`Sheet` of parts); ``.solve()`` -> a
  :class:`Derivation`;
- :func:`robot` by name (the command line's lookup), :func:`robot_from_dict` from its DH rows;
- one function per task of the registry (``statics``, ``jacobian`` …: :func:`task_function`),
  its keyword arguments the task's fields in a problem file;
- a derivation's ``result`` (sympy matrices), ``steps`` by name, ``at(...)`` other values, and
  ``to_json``/``to_text``/``to_markdown``/``to_html``, the command line's outputs;
- :func:`compile` a closed form into a vectorised numpy function;
- :func:`from_rtb`/:func:`to_rtb`, Robotics Toolbox models in and out.

Layer: above the use cases (``app``, ``grading``) and everything below them; only the command
line (``cli``) imports it (``docs/architecture.md``).

Bad input raises :class:`kinsolve.errors.KinsolveError` kinds with the command line's messages;
nothing here prints or exits.
"""
from __future__ import annotations

import importlib

# each name and the module that defines it: imported when first used, so that a command that
# needs only the loader does not load numpy, the presenters or the toolbox
NAMES = {"compile": "compiled", "Derivation": "derived", "Result": "derived", "Step": "derived",
         "Steps": "derived", "Problem": "loading", "Robot": "loading", "Sheet": "loading", "derive": "loading",
         "derive_files": "loading", "load": "loading", "robot": "loading", "robot_from_dict": "loading",
         "task_function": "loading", "from_rtb": "rtb", "to_rtb": "rtb", "KinsolveError": "..errors",
         "InputError": "..errors"}
# and one function per task registered (kinsolve.tasks.TASKS), made when first asked for; __all__
# lists them too, read from the registry when asked for (a task added by a plug-in is there)


def __getattr__(name: str):
    if name == "__all__":
        from ..tasks import TASKS
        return [*NAMES, *TASKS]
    if name in NAMES:
        module = NAMES[name]
        value = getattr(importlib.import_module("kinsolve." + module[2:] if module.startswith("..") else
                                                f"{__name__}.{module}"), name)
    else:
        from ..tasks import TASKS
        if name not in TASKS:
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
        from .loading import task_function
        value = task_function(name)
    globals()[name] = value
    return value
