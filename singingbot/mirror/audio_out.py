"""The stream's audio: nothing (software clock) or a WAV file of the samples played from clock 0.

Interim: this stands in for the perform branch's audio path (PortAudio devices, the audio clock)
until it is merged; here the run's clock is always the monotonic software clock.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import soundfile as sf

from singingbot.errors import ConfigError
from singingbot.io.audio import audio_info, load_audio


class AudioOut:
    """Play (here: write) ``source``'s audio from the moment the run's clock starts.

    Parameters
    ----------
    source : Path or None
        The media file whose audio is played (None: no audio).
    wav : Path or None
        Write the samples played here (temporary name, renamed by :meth:`close`).
    """

    def __init__(self, source: Path | None, wav: Path | None):
        if wav is not None and source is None:
            raise ConfigError(f"{wav}: --audio-out: the source has no audio track to play")
        self.source, self.wav = source, wav
        self._tmp: Path | None = None

    def start(self, clock: Callable[[], float]) -> None:
        """Begin playback at clock 0 (called by the runtime as its clock starts)."""
        if self.wav is None or self.source is None:
            return
        sr = audio_info(self.source).sample_rate
        samples = load_audio(self.source, sr)
        self._tmp = self.wav.with_name(f".{self.wav.stem}.partial-{os.getpid()}{self.wav.suffix}")
        sf.write(str(self._tmp), samples, sr, subtype="FLOAT", format="WAV")

    def close(self, *, keep: bool = True) -> None:
        if self._tmp is None:
            return
        if keep:
            os.replace(self._tmp, self.wav)
        elif self._tmp.exists():
            self._tmp.unlink()
        self._tmp = None
