"""Point clouds from PLY and PCD files, and normal estimation where a file has none.

Estimating normals is the thesis's future work (§6.2: "un sistema automático de determinación de
normales"): each point's normal is the least-variance direction of its k nearest neighbours (PCA, as
PCL's NormalEstimation), flipped towards a viewpoint inside the room.
"""

from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

_PCD_TYPES = {("F", 4): "<f4", ("F", 8): "<f8", ("I", 1): "i1", ("I", 2): "<i2", ("I", 4): "<i4",
              ("U", 1): "u1", ("U", 2): "<u2", ("U", 4): "<u4", ("I", 8): "<i8", ("U", 8): "<u8"}


def read_cloud(path):
    """Read (points (N, 3), normals (N, 3) or None) from a .ply or .pcd file; ValueError if bad."""
    path = Path(path)
    if not path.is_file():
        raise ValueError("no such file")
    suffix = path.suffix.lower()
    if suffix == ".ply":
        fields = _read_ply(path)
    elif suffix == ".pcd":
        fields = _read_pcd(path)
    else:
        raise ValueError(f"unknown point cloud format {suffix!r} (expected .ply or .pcd)")
    missing = [axis for axis in "xyz" if axis not in fields]
    if missing:
        raise ValueError(f"no {', '.join(missing)} field in the cloud")
    points = np.column_stack([fields[a] for a in "xyz"]).astype(float)
    if len(points) < 4:
        raise ValueError(f"a map needs at least 4 points, the cloud has {len(points)}")
    normals = None
    if all(f"n{a}" in fields for a in "xyz"):
        normals = np.column_stack([fields[f"n{a}"] for a in "xyz"]).astype(float)
        length = np.linalg.norm(normals, axis=1)
        if np.any(~np.isfinite(length) | (length < 1e-9)):
            raise ValueError("some normals are zero or not finite")
        normals /= length[:, None]
    keep = np.all(np.isfinite(points), axis=1)
    if not np.all(keep):
        raise ValueError(f"{np.count_nonzero(~keep)} points have non-finite coordinates")
    return points, normals


def _read_ply(path):
    from plyfile import PlyData, PlyParseError

    try:
        data = PlyData.read(str(path))
    except (PlyParseError, ValueError, OSError, IndexError, KeyError) as exc:
        raise ValueError(f"unreadable PLY ({exc})") from None
    if "vertex" not in data:
        raise ValueError("PLY has no vertex element")
    vertex = data["vertex"].data
    return {name: np.asarray(vertex[name]) for name in vertex.dtype.names}


def _read_pcd(path):
    """PCD v0.7 with DATA ascii or binary (binary_compressed is refused)."""
    raw = path.read_bytes()
    header, offset = {}, 0
    for _ in range(64):
        end = raw.find(b"\n", offset)
        if end < 0:
            raise ValueError("PCD header ends before DATA")
        line = raw[offset:end].decode("ascii", "replace").strip()
        offset = end + 1
        if not line or line.startswith("#"):
            continue
        key, _, value = line.partition(" ")
        header[key.upper()] = value.split()
        if key.upper() == "DATA":
            break
    else:
        raise ValueError("PCD header has no DATA line")
    try:
        names = header["FIELDS"]
        sizes = [int(s) for s in header["SIZE"]]
        types = header["TYPE"]
        counts = [int(c) for c in header.get("COUNT", ["1"] * len(names))]
        n_points = int(header["POINTS"][0])
        mode = header["DATA"][0]
        dtype = np.dtype([(n, _PCD_TYPES[(t, s)], (c,)) for n, s, t, c in zip(names, sizes, types, counts)])
    except (KeyError, IndexError, ValueError) as exc:
        raise ValueError(f"bad PCD header ({exc!r})") from None
    if mode == "ascii":
        table = np.loadtxt(raw[offset:].decode("ascii").splitlines(), ndmin=2)
        if table.shape[0] != n_points:
            raise ValueError(f"PCD header says {n_points} points, found {table.shape[0]}")
        columns = np.cumsum([0] + counts)
        return {n: table[:, columns[i]] for i, n in enumerate(names)}
    if mode == "binary":
        if len(raw) - offset < n_points * dtype.itemsize:
            raise ValueError(f"PCD binary data is shorter than {n_points} points")
        records = np.frombuffer(raw, dtype=dtype, count=n_points, offset=offset)
        return {n: records[n][:, 0] for n in names}
    raise ValueError(f"PCD DATA {mode!r} is not supported (use ascii or binary)")


def estimate_normals(points, neighbours=12, viewpoint=None):
    """Unit normals (N, 3) by PCA of each point's ``neighbours`` nearest points.

    Each normal is flipped to face ``viewpoint`` (default: the cloud's centroid, i.e. into a room
    seen from inside).
    """
    points = np.asarray(points, dtype=float)
    k = min(neighbours, len(points))
    _, index = cKDTree(points).query(points, k=k)
    patches = points[index] - points[index].mean(axis=1, keepdims=True)
    covariance = np.einsum("nki,nkj->nij", patches, patches)
    _, vectors = np.linalg.eigh(covariance)
    normals = vectors[:, :, 0]  # eigenvector of the smallest eigenvalue
    target = points.mean(axis=0) if viewpoint is None else np.asarray(viewpoint, dtype=float)
    flip = np.einsum("ni,ni->n", normals, target - points) < 0
    normals[flip] *= -1
    return normals / np.linalg.norm(normals, axis=1, keepdims=True)
