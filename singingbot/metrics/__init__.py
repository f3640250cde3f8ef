"""Metrics of a robot singing video: LSE-D/LSE-C (SyncNet), a weight-free lip-sync score, Emotion Dynamic
Range (EDR), and closed-loop retargeting fidelity. Entry point: :func:`evaluate` (``singingbot eval``).

Each metric is one :class:`~singingbot.metrics.metric.Metric` plug-in (:mod:`singingbot.metrics.plugins`),
listed by :mod:`singingbot.metrics.registry`. Importing this package loads neither MediaPipe nor torch;
:func:`evaluate` loads them when it runs.
"""

from singingbot.metrics.evaluator import EvalResult, evaluate
from singingbot.metrics.metric import Metric, Unavailable

__all__ = ["EvalResult", "Metric", "Unavailable", "evaluate"]
