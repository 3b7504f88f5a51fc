"""What solvers return: semantic steps, a typed result per task, coded notes. No presentation.

May import: ``kinsolve.model``, ``kinsolve.symbolic``, ``kinsolve.errors``.
"""
from ..model.formulas import Recursion
from .ids import Note, NoteCode, Quantity
from .step import Derivation, Factored, Named, Product, Step, as_matrix, evaluate, flat, make_step

__all__ = ["Derivation", "Factored", "Named", "Note", "NoteCode", "Product", "Quantity", "Recursion", "Step",
           "as_matrix", "evaluate", "flat", "make_step"]
