"""The set-cover program made small by dominance, without changing its optimum.

Over a sonar's candidate set most of the program is redundant: a point whose viewers include all
the viewers of another point is covered whenever that one is (its row is implied), and a candidate
whose view lies within another candidate's is never needed (with every pose costing one, the other
does at least as well).  Dropping dominated rows, then dominated columns, and again until nothing
changes, leaves a program with the same LP and integer optima whose every cover covers every point:
on the occluded H (18,000 points, 36,240 candidates) it keeps 5,502 rows and 2,690 columns, and
HiGHS solves its LP in 3 s instead of 300.

Containment is read off a sparse product: for sets as the rows of a 0/1 matrix ``M``,
``(M @ M.T)[p, q]`` counts what ``p`` and ``q`` share, and ``p`` lies within ``q`` when that count
is ``p``'s size.  The products are taken a block of rows at a time, so memory stays bounded.
"""

from dataclasses import dataclass

import numpy as np

BLOCK_ROWS = 2000  # rows of one product block: ~10^7 shared pairs on the shipped maps


@dataclass(frozen=True)
class ReducedCover:
    """The rows (indices into the points given) and columns (into the candidates) left, and their
    0/1 matrix (CSR, rows x columns, float64 for the solvers)."""

    rows: np.ndarray
    columns: np.ndarray
    matrix: object
    passes: int


def _containment(sets, drop_superset):
    """Mask of the rows of the 0/1 CSR ``sets`` to drop: with ``drop_superset``, every row holding
    another row's set; without, every row lying within another's.  Of equal rows the first stays."""
    sizes = np.diff(sets.indptr)
    transposed = sets.T.tocsr()
    drop = np.zeros(sets.shape[0], dtype=bool)
    for start in range(0, sets.shape[0], BLOCK_ROWS):
        shared = (sets[start:start + BLOCK_ROWS] @ transposed).tocoo()
        inner, outer = shared.row + start, shared.col
        within = (shared.data == sizes[inner]) & (inner != outer)  # inner's set lies within outer's
        equal = sizes[outer] == sizes[inner]
        if drop_superset:
            drop[outer[within & ~(equal & (outer < inner))]] = True
        else:
            drop[inner[within & ~(equal & (inner < outer))]] = True
    return drop


def reduce_cover(sees):
    """The dominance-reduced set-cover program of ``sees`` (CSR, candidates x points, nonzero where
    a candidate sees a point; every point seen by some candidate): a ReducedCover."""
    sees = sees.tocsr().astype(bool).astype(np.int32)
    covering = sees.T.tocsr()  # points x candidates
    rows = np.arange(covering.shape[0])
    columns = np.flatnonzero(np.diff(sees.indptr) > 0)
    passes = 0
    while True:
        passes += 1
        dropped_rows = _containment(covering[rows][:, columns].tocsr(), drop_superset=True)
        rows = rows[~dropped_rows]
        views = sees[columns][:, rows].tocsr()
        dropped_columns = _containment(views, drop_superset=False) | (np.diff(views.indptr) == 0)
        columns = columns[~dropped_columns]
        if not dropped_rows.any() and not dropped_columns.any():
            break
    matrix = covering[rows][:, columns].tocsr().astype(np.float64)
    return ReducedCover(rows, columns, matrix, passes)
