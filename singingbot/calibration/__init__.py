"""Closed-loop calibration of BS2Action anchors and measurement of command-to-face latency."""

from singingbot.calibration.anchor_calibration import AnchorResult, calibrate, summarize_anchor_errors, write_report
from singingbot.calibration.perception import CameraPerception, Perception, Reading, SimPerception
from singingbot.calibration.targets import KEY_CHANNELS, AnchorTarget, anchor_targets

__all__ = [
    "KEY_CHANNELS",
    "AnchorResult",
    "AnchorTarget",
    "CameraPerception",
    "Perception",
    "Reading",
    "SimPerception",
    "anchor_targets",
    "calibrate",
    "summarize_anchor_errors",
    "write_report",
]
