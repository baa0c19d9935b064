"""Sparse assembly with a pattern computed once.

Element matrices are scattered into a CSR matrix whose sparsity pattern
depends only on the mesh, so the (row, col) -> CSR slot map is computed once
and each assembly is a single ``np.bincount``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


class Pattern:
    def __init__(self, rows: np.ndarray, cols: np.ndarray, n: int):
        keys = rows.astype(np.int64) * n + cols.astype(np.int64)
        unique, self.slot = np.unique(keys, return_inverse=True)
        self.n = n
        self.nnz = unique.size
        self.indices = (unique % n).astype(np.int32)
        row_of = unique // n
        self.indptr = np.searchsorted(row_of, np.arange(n + 1)).astype(np.int32)

    def csr(self, values: np.ndarray) -> sp.csr_matrix:
        data = np.bincount(self.slot, weights=values, minlength=self.nnz)
        return sp.csr_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))
