"""``--robot sim|MODULE:CLASS`` -> a connected-later robot object.

Interim: this stands in for the perform branch's robot factory (``singingbot.robots``) until it is merged.
"""

from __future__ import annotations

import importlib
import os
from pathlib import Path
from typing import Any

from singingbot.errors import ConfigError

REQUIRED_METHODS = ("connect", "send_action", "disconnect")


def make_robot(spec: str, *, fps: float, record: Path | None = None, audio: Path | None = None, size: int = 256,
               seed: int = 0, viewer: bool = False) -> Any:  # fmt: skip
    """Build the robot named by ``spec`` (not yet connected).

    Raises
    ------
    ConfigError
        Unknown name, unimportable module, missing class or a class without the robot methods.
    """
    if spec == "sim":
        from singingbot.mirror.sim_head import RealtimeSimHead

        if viewer and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise ConfigError(
                "--viewer needs a display (DISPLAY/WAYLAND_DISPLAY unset); run under Xvfb or drop --viewer"
            )
        return RealtimeSimHead(fps, size=size, record=record, audio=audio, seed=seed, viewer=viewer)
    if ":" not in spec:
        raise ConfigError(f"--robot {spec}: unknown robot; expected sim or MODULE:CLASS")
    module_name, _, class_name = spec.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ConfigError(f"--robot {spec}: cannot import module {module_name!r}: {exc}") from None
    cls = getattr(module, class_name, None)
    if cls is None:
        raise ConfigError(f"--robot {spec}: module {module_name!r} has no class {class_name!r}")
    missing = [m for m in REQUIRED_METHODS if not callable(getattr(cls, m, None))]
    if missing:
        raise ConfigError(f"--robot {spec}: class {class_name} lacks {', '.join(missing)}")
    if record is not None or viewer:
        option = "--record" if record is not None else "--viewer"
        raise ConfigError(f"--robot {spec}: {option} needs --robot sim (only the simulated head renders)")
    return cls()
