"""Where the user-supplied metric model files come from: a command-line option, else an environment variable."""

import os
from pathlib import Path

SYNCNET_ENV = "SINGINGBOT_SYNCNET_WEIGHTS"
HSEMOTION_ENV = "SINGINGBOT_HSEMOTION_MODEL"

SYNCNET_SOURCE = (
    "syncnet_v2.model, the standard SyncNet weights: fetched by download_model.sh of joonson/syncnet_python "
    "(also used by the Wav2Lip evaluation scripts); pass it with --syncnet-weights or set " + SYNCNET_ENV
)
HSEMOTION_SOURCE = (
    "an HSEmotion valence-arousal ONNX model (enet_b0_8_va_mtl.onnx, mbf_va_mtl.onnx or mobilevit_va_mtl.onnx "
    "from the HSEmotion / EmotiEffLib releases); pass it with --emotion-model or set " + HSEMOTION_ENV
)


def resolve(option: str | Path | None, env_var: str) -> Path | None:
    """The file named by ``option``, else by ``$env_var``, else None (existence is checked by the loader)."""
    if option:
        return Path(option)
    value = os.environ.get(env_var, "").strip()
    return Path(value) if value else None
