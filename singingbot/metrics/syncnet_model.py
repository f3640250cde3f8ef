"""SyncNet (Chung & Zisserman 2016), the ``syncnet_python`` layout, in PyTorch.

The module and parameter names (``netcnnaud``, ``netfcaud``, ``netcnnlip``, ``netfclip`` and their
``nn.Sequential`` indices) are those of ``SyncNetModel.S`` in joonson/syncnet_python, so the standard
``syncnet_v2.model`` state dict (the file behind every published LSE-D / LSE-C, fetched by that
repository's ``download_model.sh`` and used by the Wav2Lip evaluation scripts) loads into it unchanged.

Inputs, as the standard evaluation feeds them:

- audio: ``(N, 1, 13, 20)`` float32, 13 MFCCs x 20 frames at 100 Hz (0.2 s = 5 video frames at 25 fps);
- video: ``(N, 3, 5, 224, 224)`` float32, 5 consecutive 224x224 face crops, **BGR** channel order,
  raw pixel values 0..255 (no normalisation).

Both streams map to a 1024-d embedding; the sync distance is the Euclidean distance between them.
``torch`` is imported by this module, so import it only when LSE is wanted.
"""

from __future__ import annotations

from pathlib import Path

import torch
from torch import nn

from singingbot.errors import MissingResourceError

EMBEDDING_DIM = 1024
AUDIO_INPUT_SHAPE = (1, 13, 20)
"""Per-sample audio input: channel, MFCC coefficients, MFCC frames."""
VIDEO_INPUT_SHAPE = (3, 5, 224, 224)
"""Per-sample video input: BGR channel, frames, height, width."""


def _conv2d_block(c_in: int, c_out: int, kernel: tuple[int, int], padding: tuple[int, int]) -> list[nn.Module]:
    return [
        nn.Conv2d(c_in, c_out, kernel_size=kernel, stride=(1, 1), padding=padding),
        nn.BatchNorm2d(c_out),
        nn.ReLU(),
    ]


def _conv3d_block(
    c_in: int, c_out: int, kernel: tuple[int, int, int], stride: tuple[int, int, int], padding: tuple[int, int, int]
) -> list[nn.Module]:
    return [
        nn.Conv3d(c_in, c_out, kernel_size=kernel, stride=stride, padding=padding),
        nn.BatchNorm3d(c_out),
        nn.ReLU(),
    ]


def _fc_head(dim: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(512, 512), nn.BatchNorm1d(512), nn.ReLU(), nn.Linear(512, dim))


class SyncNet(nn.Module):
    """The two-stream SyncNet of syncnet_python (``SyncNetModel.S``).

    Parameters
    ----------
    embedding_dim : int
        Output size of both streams (1024 in ``syncnet_v2.model``).
    """

    def __init__(self, embedding_dim: int = EMBEDDING_DIM):
        super().__init__()
        # Audio: 13 x 20 MFCC patch -> 512 x 1 x 1.
        self.netcnnaud = nn.Sequential(
            *_conv2d_block(1, 64, (3, 3), (1, 1)),
            nn.MaxPool2d(kernel_size=(1, 1), stride=(1, 1)),
            *_conv2d_block(64, 192, (3, 3), (1, 1)),
            nn.MaxPool2d(kernel_size=(3, 3), stride=(1, 2)),
            *_conv2d_block(192, 384, (3, 3), (1, 1)),
            *_conv2d_block(384, 256, (3, 3), (1, 1)),
            *_conv2d_block(256, 256, (3, 3), (1, 1)),
            nn.MaxPool2d(kernel_size=(3, 3), stride=(2, 2)),
            *_conv2d_block(256, 512, (5, 4), (0, 0)),
        )
        self.netfcaud = _fc_head(embedding_dim)
        self.netfclip = _fc_head(embedding_dim)
        # Video: 5 x 224 x 224 BGR -> 512 x 1 x 1 x 1.
        self.netcnnlip = nn.Sequential(
            *_conv3d_block(3, 96, (5, 7, 7), (1, 2, 2), (0, 0, 0)),
            nn.MaxPool3d(kernel_size=(1, 3, 3), stride=(1, 2, 2)),
            *_conv3d_block(96, 256, (1, 5, 5), (1, 2, 2), (0, 1, 1)),
            nn.MaxPool3d(kernel_size=(1, 3, 3), stride=(1, 2, 2), padding=(0, 1, 1)),
            *_conv3d_block(256, 256, (1, 3, 3), (1, 1, 1), (0, 1, 1)),
            *_conv3d_block(256, 256, (1, 3, 3), (1, 1, 1), (0, 1, 1)),
            *_conv3d_block(256, 256, (1, 3, 3), (1, 1, 1), (0, 1, 1)),
            nn.MaxPool3d(kernel_size=(1, 3, 3), stride=(1, 2, 2)),
            *_conv3d_block(256, 512, (1, 6, 6), (1, 1, 1), (0, 0, 0)),
        )

    def forward_aud(self, x: torch.Tensor) -> torch.Tensor:
        """Audio embeddings, (N, 1, 13, 20) -> (N, embedding_dim)."""
        mid = self.netcnnaud(x)
        return self.netfcaud(mid.reshape(mid.shape[0], -1))

    def forward_lip(self, x: torch.Tensor) -> torch.Tensor:
        """Video embeddings, (N, 3, 5, 224, 224) -> (N, embedding_dim)."""
        mid = self.netcnnlip(x)
        return self.netfclip(mid.reshape(mid.shape[0], -1))


def _check_keys(path: Path, state: dict, model: SyncNet) -> None:
    expected = {k: v for k, v in model.state_dict().items() if not k.endswith("num_batches_tracked")}
    missing = [k for k in expected if k not in state]
    unexpected = [k for k in state if k not in expected and not k.endswith("num_batches_tracked")]
    if missing or unexpected:
        detail = f"missing {missing[0]!r}" if missing else f"unexpected {unexpected[0]!r}"
        raise MissingResourceError(
            f"{path}: not a syncnet_v2.model state dict ({detail}; {len(missing)} missing, "
            f"{len(unexpected)} unexpected keys)"
        )
    for key, ref in expected.items():
        if tuple(state[key].shape) != tuple(ref.shape):
            raise MissingResourceError(
                f"{path}: not a syncnet_v2.model state dict ({key!r} has shape {tuple(state[key].shape)}, "
                f"expected {tuple(ref.shape)})"
            )


def load_syncnet(path: str | Path) -> SyncNet:
    """Build :class:`SyncNet` and load a ``syncnet_v2.model``-style state dict into it (eval mode, CPU).

    Parameters
    ----------
    path : str or Path
        A ``torch.save``-d state dict with the syncnet_python parameter names.

    Raises
    ------
    MissingResourceError
        The file is absent, is not a torch state dict, or its keys/shapes differ from the architecture.
    """
    path = Path(path)
    if not path.is_file():
        raise MissingResourceError(f"{path}: SyncNet weights file not found")
    try:
        state = torch.load(str(path), map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises UnpicklingError, RuntimeError, ... for foreign files
        raise MissingResourceError(f"{path}: cannot read as a torch state dict ({exc.__class__.__name__})") from None
    if not isinstance(state, dict):
        raise MissingResourceError(f"{path}: holds a {type(state).__name__}, expected a state dict")
    model = SyncNet()
    _check_keys(path, state, model)
    model.load_state_dict(state, strict=False)
    model.eval()
    return model
