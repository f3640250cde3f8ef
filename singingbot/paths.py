"""Where the repository's data folders (configs/, models/, assets) live.

The package is used from a checkout (``pip install -e .``); ``SINGINGBOT_HOME`` overrides the root.
"""

import os
from pathlib import Path


def project_root() -> Path:
    """Return the checkout root that holds ``configs/`` and ``models/``."""
    env = os.environ.get("SINGINGBOT_HOME")
    return Path(env) if env else Path(__file__).resolve().parents[1]


def configs_dir() -> Path:
    return project_root() / "configs"


def models_dir() -> Path:
    return project_root() / "models"


def assets_dir() -> Path:
    """Bundled small inputs that we created ourselves (default song, demo track)."""
    return project_root() / "assets"
