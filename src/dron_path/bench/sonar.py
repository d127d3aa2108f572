"""Speed of the sonar check and of recommend_pose, vectorised against the thesis's per-point loop.

    python -m dron_path.bench.sonar [--loop-poses 5]

Cases, side by side in one run: one pose over the 10,000-point square map; 1,000 poses in one batch
over it; one pose over a 1,000,000-point square room (the same walls sampled 10 x finer each way).
The loop is §4.4.3's algorithm in plain Python; for the batch it is timed on ``--loop-poses`` poses
and scaled, since 1,000 looped poses would take minutes.  Then occlusion's cost per map, and the
candidate grid's visibility (23,120 poses, occluded) on the square at 10,000, 40,000 and 160,000
points, all pairs against the cell index (dron_path.coverage.cone_index), checked equal.
"""

import argparse
import time

import numpy as np
from scipy import sparse

from dron_path import resources
from dron_path.coverage.candidates import CandidateGrid, CandidateSet, grid_poses
from dron_path.coverage.cone_index import visibility_matrix
from dron_path.coverage.coverage import Coverage
from dron_path.coverage.neighbours import neighbour_graph
from dron_path.coverage.sonar import SonarCone, sonar_cone_visible, sonar_cone_visible_loop
from dron_path.world.maps import load_map, sample_walls


def _best_time(function, repeat):
    """Best of ``repeat`` wall times [s] of ``function()`` and its last result."""
    best, result = np.inf, None
    for _ in range(repeat):
        began = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - began)
    return best, result


def random_poses(bounds, count, rng):
    """``count`` poses drawn uniformly inside ``bounds`` (4 x [min, max])."""
    return rng.uniform(bounds[:, 0], bounds[:, 1], size=(count, 4))


def _row(case, points, poses, vector_s, loop_s, note=""):
    print(f"{case:<34}{points:>10,}{poses:>7}{vector_s * 1e3:>13.3f}{loop_s * 1e3:>13.1f}{loop_s / vector_s:>10.0f}x  {note}")


def occlusion_rows(rng):
    """Occlusion's cost and effect per map: 1,000 random free poses occluded and not, and the
    candidate set's precompute both ways."""
    print("\nocclusion (walls and obstacles hide what is behind them), 1,000 free poses; times in ms")
    print(f"{'map':<8}{'points':>8}{'seen, thesis':>14}{'seen, occluded':>16}{'hidden':>8}"
          f"{'thesis ms':>11}{'occluded ms':>13}{'ratio':>7}{'candidates s, thesis / occluded':>34}")
    for name in ("square", "L", "H", "office"):
        room = load_map(name)
        poses = random_poses(room.bounds, 4000, rng)
        poses = poses[room.surfaces.is_free(poses[:, :3], 0.3)][:1000]
        thesis, occluding = SonarCone(occlusion=False), SonarCone(occlusion=True)
        plain_s, plain = _best_time(lambda: sonar_cone_visible(room.points, room.normals, poses, thesis, room.surfaces), 2)
        hidden_s, hidden = _best_time(lambda: sonar_cone_visible(room.points, room.normals, poses, occluding,
                                                                 room.surfaces), 2)
        times = []
        for cone in (thesis, occluding):
            began = time.perf_counter()
            CandidateSet(Coverage(room, cone))
            times.append(time.perf_counter() - began)
        seen, kept = np.count_nonzero(plain), np.count_nonzero(hidden)
        print(f"{name:<8}{len(room):>8}{seen:>14}{kept:>16}{1 - kept / max(seen, 1):>8.1%}{plain_s * 1e3:>11.0f}"
              f"{hidden_s * 1e3:>13.0f}{hidden_s / plain_s:>7.2f}{times[0]:>20.1f} / {times[1]:.1f}")


def all_pairs_matrix(points, normals, poses, cone, surfaces, batch=500):
    """The candidate visibility as it was computed before the cell index: every pose against every
    point, ``batch`` poses at a time (the reference the index is timed and checked against)."""
    return sparse.vstack([sparse.csr_matrix(sonar_cone_visible(points, normals, poses[first:first + batch], cone,
                                                               surfaces))
                          for first in range(0, len(poses), batch)], format="csr")


def index_rows(maps=("square.yaml", "density/square_0.05.yaml", "density/square_0.025.yaml")):
    """The candidate grid's visibility, all pairs and through the cell index, side by side."""
    print("\ncandidate visibility, occluded: all pairs against the cell index (the same matrix); times in s")
    print(f"{'map':<40}{'points':>9}{'poses':>8}{'visible pairs':>15}{'all pairs':>11}{'index':>8}{'ratio':>8}")
    cone = SonarCone(occlusion=True)
    for name in maps:
        room = load_map(resources.config_path("maps", name))
        poses = grid_poses(room, CandidateGrid.from_dict())
        pairs_s, every = _best_time(lambda: all_pairs_matrix(room.points, room.normals, poses, cone, room.surfaces), 1)
        index_s, indexed = _best_time(lambda: visibility_matrix(room.points, room.normals, poses, cone, room.surfaces), 1)
        assert (every != indexed).nnz == 0, f"{name}: the cell index and all pairs disagree"
        print(f"{name:<40}{len(room):>9,}{len(poses):>8,}{every.nnz:>15,}{pairs_s:>11.1f}{index_s:>8.1f}"
              f"{pairs_s / index_s:>7.1f}x")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--loop-poses", type=int, default=5, help="poses the loop is timed on for the batch case")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    cone = SonarCone()
    square = load_map("square")
    points, normals = square.points, square.normals
    poses = random_poses(square.bounds, 1000, rng)

    print("sonar cone check, best of repeated runs; times in ms")
    print(f"{'case':<34}{'points':>10}{'poses':>7}{'vectorised':>13}{'thesis loop':>13}{'ratio':>11}")
    one = poses[0]
    vector_s, fast = _best_time(lambda: sonar_cone_visible(points, normals, one, cone), 50)
    loop_s, slow = _best_time(lambda: sonar_cone_visible_loop(points, normals, one, cone), 3)
    assert np.array_equal(fast, slow), "vectorised and loop disagree"
    _row("one pose, square map", len(points), 1, vector_s, loop_s)

    batch_s, _ = _best_time(lambda: sonar_cone_visible(points, normals, poses, cone), 3)
    few = poses[:args.loop_poses]
    loop_few_s, _ = _best_time(lambda: [sonar_cone_visible_loop(points, normals, p, cone) for p in few], 1)
    _row("1,000 poses in one batch", len(points), len(poses), batch_s, loop_few_s * len(poses) / len(few),
         f"(loop timed on {len(few)} poses)")
    print(f"{'':<34}{'':>10}{'':>7}{batch_s / len(poses) * 1e6:>10.1f} us a pose in the batch")

    fine_points, fine_normals, _ = sample_walls(square.walls, square.height, 500, 0.01)
    vector_s, fast = _best_time(lambda: sonar_cone_visible(fine_points, fine_normals, one, cone), 5)
    loop_s, slow = _best_time(lambda: sonar_cone_visible_loop(fine_points, fine_normals, one, cone), 1)
    assert np.array_equal(fast, slow), "vectorised and loop disagree"
    _row("one pose, 1,000,000-point room", len(fine_points), 1, vector_s, loop_s)

    occlusion_rows(rng)
    index_rows()

    print("\nneighbour graph and recommend_pose (§4.4.4), square map; times in ms")
    graph_s, graph = _best_time(lambda: neighbour_graph(points), 3)
    print(f"{'Delaunay neighbour graph (once per map)':<48}{graph_s * 1e3:>10.1f}")
    coverage = Coverage(square, cone, graph=graph)
    recommend_s, _ = _best_time(coverage.recommend, 3)
    print(f"{'recommend_pose, nothing seen (worst case)':<48}{recommend_s * 1e3:>10.1f}")
    for pose in poses[:10]:
        coverage.mark(pose)
    recommend_s, _ = _best_time(coverage.recommend, 3)
    print(f"{'recommend_pose, after 10 random poses':<48}{recommend_s * 1e3:>10.1f}   ({coverage.fraction:.0%} seen)")


if __name__ == "__main__":
    main()
