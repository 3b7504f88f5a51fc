"""The few operations the recursions need on sympy matrices and numpy arrays alike (numpy with
leading batch dimensions, one per point)."""
from __future__ import annotations


def symbolic(x) -> bool:
    # asked of the type: on a sympy matrix the property would collect every entry's symbols
    return hasattr(type(x), "free_symbols")


def cross(a, b):
    if symbolic(a):
        return a.cross(b)
    import numpy as np                   # by components: np.cross costs ~50x more on 3x1 columns
    a0, a1, a2 = a[..., 0, :], a[..., 1, :], a[..., 2, :]
    b0, b1, b2 = b[..., 0, :], b[..., 1, :], b[..., 2, :]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-2)


def scalar(k):
    """A 1x1 operand as a factor: the entry of a sympy matrix, a numpy array as it is (it broadcasts)."""
    return k[0, 0] if symbolic(k) else k


def rows(x, start: int, stop: int):
    return x[start:stop, :] if symbolic(x) else x[..., start:stop, :]


def stack(parts):
    if symbolic(parts[0]):
        import sympy
        return sympy.ImmutableMatrix.vstack(*parts)
    import numpy as np
    return np.concatenate(parts, axis=-2)
