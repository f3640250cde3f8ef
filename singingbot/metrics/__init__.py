"""Metrics of a robot singing video: LSE-D/LSE-C (SyncNet), a weight-free lip-sync score, Emotion Dynamic
Range (EDR), and closed-loop retargeting fidelity. Entry point: :func:`evaluate` (``singingbot eval``).

Importing this package loads neither MediaPipe nor torch; :func:`evaluate` loads them when it runs.
"""

from singingbot.metrics.evaluator import EvalResult, evaluate

__all__ = ["EvalResult", "evaluate"]
