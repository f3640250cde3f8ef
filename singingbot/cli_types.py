"""Argument types shared by the command lines (argparse turns their errors into one usage line, exit 2)."""

import argparse

MIN_FPS, MAX_FPS = 1.0, 240.0


def frame_rate(text: str) -> float:
    """A frame rate in frames per second, within [1, 240]."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected frames per second, got {text!r}") from None
    if not MIN_FPS <= value <= MAX_FPS:
        raise argparse.ArgumentTypeError(f"expected frames per second in [{MIN_FPS:g}, {MAX_FPS:g}], got {value}")
    return value
