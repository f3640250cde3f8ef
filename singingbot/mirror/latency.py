"""Per-frame latency statistics: frame arrival -> command sent."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LatencySummary:
    """Percentiles of per-frame latencies, in milliseconds."""

    n: int
    p50_ms: float
    p99_ms: float
    max_ms: float

    def format(self) -> str:
        return f"latency frame arrival -> command sent: p50 {self.p50_ms:.1f} ms, p99 {self.p99_ms:.1f} ms, max {self.max_ms:.1f} ms ({self.n} frames)"


def summarize(latencies_s: np.ndarray) -> LatencySummary:
    """p50 / p99 / max of ``latencies_s`` (seconds) in milliseconds; NaN for no frames."""
    x = np.asarray(latencies_s, dtype=np.float64) * 1000.0
    if x.size == 0:
        return LatencySummary(0, float("nan"), float("nan"), float("nan"))
    return LatencySummary(int(x.size), float(np.percentile(x, 50)), float(np.percentile(x, 99)), float(x.max()))
