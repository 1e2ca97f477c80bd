"""Small dense linear algebra for the kernels, without BLAS.

numba compiles ``@`` and ``np.linalg`` on 2-D arrays to calls into SciPy's BLAS
and LAPACK, which would make SciPy a hidden dependency (a kernel cached where
SciPy was installed then aborts where it is not).  The matrices here are 2x2 and
4x4, where plain loops are also faster than a BLAS call.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.core.jit import kernel


@kernel
def matvec(m, v):
    """m v for a small matrix m and vector v."""
    out = np.zeros(m.shape[0])
    matvec_into(m, v, out)
    return out


@kernel(inline=True)
def matvec_into(m, v, out):
    """:func:`matvec` into ``out``."""
    rows, cols = m.shape
    for i in range(rows):
        acc = 0.0
        for j in range(cols):
            acc += m[i, j] * v[j]
        out[i] = acc


@kernel
def matmul(a, b):
    """a b for small matrices."""
    rows, inner = a.shape
    cols = b.shape[1]
    out = np.zeros((rows, cols))
    for i in range(rows):
        for j in range(cols):
            acc = 0.0
            for k in range(inner):
                acc += a[i, k] * b[k, j]
            out[i, j] = acc
    return out


@kernel
def transpose_matvec(m, v):
    """m^T v for a small matrix m."""
    rows, cols = m.shape
    out = np.zeros(cols)
    for j in range(cols):
        acc = 0.0
        for i in range(rows):
            acc += m[i, j] * v[i]
        out[j] = acc
    return out


@kernel
def inverse2(m):
    """Inverse of a 2x2 matrix (callers check the determinant first)."""
    det = m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]
    inv = np.empty((2, 2))
    inv[0, 0] = m[1, 1] / det
    inv[0, 1] = -m[0, 1] / det
    inv[1, 0] = -m[1, 0] / det
    inv[1, 1] = m[0, 0] / det
    return inv
