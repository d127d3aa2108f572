"""The dominance-reduced set-cover program (dron_path.planning.cover_reduction) against the whole
one: the same LP and integer optima, and every cover of what is left covers every point (no roscore)."""
import numpy as np
import pytest
from scipy import sparse
from scipy.optimize import Bounds, LinearConstraint, linprog, milp

from dron_path.planning.cover_reduction import reduce_cover


def random_program(seed, candidates=60, points=80, density=0.12):
    """A candidates x points 0/1 matrix, every point seen by one candidate at least, with duplicated
    and nested views and points (the character of a sonar's candidate set)."""
    rng = np.random.default_rng(seed)
    sees = rng.random((candidates, points)) < density
    sees[rng.integers(candidates, size=points), np.arange(points)] = True
    sees[1] = sees[0]                       # two candidates seeing the same
    sees[2] = sees[3] & (rng.random(points) < 0.5)   # one seeing part of another's view
    sees[:, 1] = sees[:, 0]                 # two points seen by the same
    return sparse.csr_matrix(sees)


def lp_optimum(covering):
    result = linprog(np.ones(covering.shape[1]), A_ub=-covering, b_ub=-np.ones(covering.shape[0]), bounds=(0, 1),
                     method="highs")
    assert result.status == 0
    return result.fun


def ip_optimum(covering):
    result = milp(np.ones(covering.shape[1]), constraints=LinearConstraint(covering, lb=1.0),
                  integrality=np.ones(covering.shape[1]), bounds=Bounds(0, 1), options={"mip_rel_gap": 0.0})
    assert result.status == 0
    return round(result.fun), np.flatnonzero(result.x > 0.5)


@pytest.mark.parametrize("seed", range(6))
def test_the_reduced_program_keeps_the_lp_and_integer_optima(seed):
    sees = random_program(seed)
    whole = sees.T.tocsr().astype(float)
    reduced = reduce_cover(sees)
    assert len(reduced.rows) < sees.shape[1] and len(reduced.columns) < sees.shape[0]
    assert lp_optimum(reduced.matrix) == pytest.approx(lp_optimum(whole), abs=1e-7)
    optimum, chosen = ip_optimum(reduced.matrix)
    assert optimum == ip_optimum(whole)[0]
    # the reduced program's cover, in candidates' numbers, sees every point of the whole
    assert np.all(np.asarray(sees[reduced.columns[chosen]].sum(axis=0)).ravel() >= 1)


@pytest.mark.parametrize("seed", range(6))
def test_every_cover_of_what_is_left_covers_every_point(seed):
    """Not only the optimum's: random covers of the reduced rows by the columns left (each row's
    first column, then its others at random) see every point of the whole program."""
    sees = random_program(seed)
    reduced = reduce_cover(sees)
    rng = np.random.default_rng(seed)
    matrix = reduced.matrix.tocsr()
    for _ in range(20):
        chosen = {int(rng.choice(matrix.indices[matrix.indptr[r]:matrix.indptr[r + 1]])) for r in range(matrix.shape[0])}
        views = sees[reduced.columns[sorted(chosen)]]
        assert np.all(np.asarray(views.sum(axis=0)).ravel() >= 1)


def test_of_equal_rows_and_columns_the_first_stays_and_nested_ones_go():
    sees = sparse.csr_matrix(np.array([
        [1, 1, 0, 0],   # candidate 0
        [1, 1, 0, 0],   # candidate 1: as 0 -> goes
        [0, 0, 1, 1],   # candidate 2
        [0, 0, 1, 0],   # candidate 3: within 2 -> goes
    ], dtype=bool))
    reduced = reduce_cover(sees)
    np.testing.assert_array_equal(reduced.columns, [0, 2])
    # points 0 and 1 seen by the same candidates: 0 stays; point 3's viewers lie within point 2's,
    # so covering 3 covers 2: 2 goes
    np.testing.assert_array_equal(reduced.rows, [0, 3])
    assert reduced.matrix.shape == (2, 2) and reduced.matrix.toarray().tolist() == [[1, 0], [0, 1]]


def test_a_candidate_seeing_nothing_is_dropped_and_one_point_alone_is_kept():
    sees = sparse.csr_matrix(np.array([[0, 0], [1, 0], [0, 1]], dtype=bool))
    reduced = reduce_cover(sees)
    np.testing.assert_array_equal(reduced.columns, [1, 2])
    np.testing.assert_array_equal(reduced.rows, [0, 1])


def test_blocks_give_what_one_product_gives(monkeypatch):
    import dron_path.planning.cover_reduction as cover_reduction

    sees = random_program(7, candidates=90, points=120)
    whole = reduce_cover(sees)
    monkeypatch.setattr(cover_reduction, "BLOCK_ROWS", 7)
    blocked = reduce_cover(sees)
    np.testing.assert_array_equal(whole.rows, blocked.rows)
    np.testing.assert_array_equal(whole.columns, blocked.columns)
