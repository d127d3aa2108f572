"""Position error statistics of an estimate against ground truth (RMS and max), for the benchmarks."""

import numpy as np


def position_errors(estimates, truths):
    """Euclidean errors [m] between paired (N, 3) estimates and ground truths."""
    estimates, truths = np.asarray(estimates, float).reshape(-1, 3), np.asarray(truths, float).reshape(-1, 3)
    if estimates.shape != truths.shape:
        raise ValueError(f"{estimates.shape} estimates for {truths.shape} truths")
    return np.linalg.norm(estimates - truths, axis=1)


def summary(errors):
    """{rms, max, mean, samples} of an error series [m]; NaN entries (no estimate) are skipped."""
    errors = np.asarray(errors, float)
    errors = errors[np.isfinite(errors)]
    if errors.size == 0:
        return {"rms": float("nan"), "max": float("nan"), "mean": float("nan"), "samples": 0}
    return {"rms": float(np.sqrt(np.mean(errors ** 2))), "max": float(errors.max()), "mean": float(errors.mean()),
            "samples": int(errors.size)}
