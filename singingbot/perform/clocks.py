"""Audio playback clocks: where in the song the listener is now, in seconds.

- :class:`PortAudioClock`: plays the song through PortAudio (``sounddevice``); the position is the
  sample at the DAC now (``stream.time`` against the callback's ``outputBufferDacTime``), so it
  follows the sound card's clock and includes its output latency.
- :class:`SoftwareClock` (``--audio-out none``): monotonic time since start, for machines without
  a sound card (CI).
- :class:`WavOutClock` (``--audio-out FILE.wav``): the software clock, and on stop it writes exactly
  the samples that would have been played up to the clock's position (float32 WAV, the song's
  rate; all of them when the song ended), so a run can be checked offline.

Positions before the first sample is heard are negative; after the song they keep growing.
"""

import threading
import time
from abc import ABC, abstractmethod
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.errors import AudioDeviceError, ConfigError


class Clock(ABC):
    """A song's playback position.

    Parameters
    ----------
    samples : (n,) float32 mono samples of the song, in [-1, 1]
    sample_rate : Hz
    """

    def __init__(self, samples: np.ndarray, sample_rate: int):
        self.samples = np.ascontiguousarray(samples, dtype=np.float32)
        self.sample_rate = int(sample_rate)

    @property
    def duration_s(self) -> float:
        return len(self.samples) / self.sample_rate

    @abstractmethod
    def start(self) -> None:
        """Start playing; position 0 is the song's first sample."""

    @abstractmethod
    def position_s(self) -> float:
        """Seconds of the song heard so far (negative before the first sample)."""

    @abstractmethod
    def stop(self) -> None:
        """Stop playing (idempotent)."""


class SoftwareClock(Clock):
    """``time.monotonic()`` since :meth:`start`; plays nothing."""

    def __init__(self, samples: np.ndarray, sample_rate: int):
        super().__init__(samples, sample_rate)
        self._t0: float | None = None
        self._stopped_at: float | None = None

    def start(self) -> None:
        self._t0 = time.monotonic()

    def position_s(self) -> float:
        if self._t0 is None:
            return 0.0
        now = self._stopped_at if self._stopped_at is not None else time.monotonic()
        return now - self._t0

    def stop(self) -> None:
        if self._t0 is not None and self._stopped_at is None:
            self._stopped_at = time.monotonic()


class WavOutClock(SoftwareClock):
    """The software clock; :meth:`stop` writes the samples played so far to ``path`` (temp name, then rename)."""

    def __init__(self, samples: np.ndarray, sample_rate: int, path: str | Path):
        super().__init__(samples, sample_rate)
        self.path = Path(path)
        self.samples_written: int | None = None

    def stop(self) -> None:
        if self.samples_written is not None:
            return
        super().stop()
        import soundfile as sf

        from singingbot.io.outputs import atomic_output

        n = int(np.clip(round(self.position_s() * self.sample_rate), 0, len(self.samples)))
        with atomic_output(self.path) as tmp:
            sf.write(str(tmp), self.samples[:n], self.sample_rate, format="WAV", subtype="FLOAT")
        self.samples_written = n


def _sounddevice() -> Any:
    try:
        import sounddevice
    except OSError as exc:  # the PortAudio shared library is missing
        raise AudioDeviceError(
            f"PortAudio is not available ({exc}); install libportaudio2, or use --audio-out none"
        ) from None
    return sounddevice


class PortAudioClock(Clock):
    """Play the song through PortAudio and report the DAC position.

    Parameters
    ----------
    samples, sample_rate : the song
    device : PortAudio output device (index or name substring; None: the default output)

    Attributes
    ----------
    frames_consumed : samples handed to PortAudio so far (the song, then silence)
    """

    def __init__(self, samples: np.ndarray, sample_rate: int, *, device: int | str | None = None):
        super().__init__(samples, sample_rate)
        self._sd = _sounddevice()
        self.device = device
        try:
            info = self._sd.query_devices(device, "output")
            self._sd.check_output_settings(device=device, channels=1, dtype="float32", samplerate=self.sample_rate)
        except (ValueError, self._sd.PortAudioError) as exc:
            name = "default output" if device is None else repr(device)
            raise AudioDeviceError(
                f"--audio-device {name}: no usable output device ({_first_line(exc)}); "
                "list devices with python -m sounddevice, or use --audio-out none"
            ) from None
        self.device_name = str(info["name"])
        self._lock = threading.Lock()
        self.frames_consumed = 0
        self._block: tuple[int, float] | None = None
        self._stream: Any = None

    def _callback(self, outdata: np.ndarray, frames: int, time_info: Any, status: Any) -> None:
        with self._lock:
            i = self.frames_consumed
            n = max(0, min(frames, len(self.samples) - i))
            outdata[:n, 0] = self.samples[i : i + n]
            outdata[n:, 0] = 0.0
            self._block = (i, float(time_info.outputBufferDacTime))
            self.frames_consumed = i + frames

    def start(self) -> None:
        try:
            self._stream = self._sd.OutputStream(
                samplerate=self.sample_rate,
                channels=1,
                dtype="float32",
                device=self.device,
                callback=self._callback,
                latency="high",
            )
            self._stream.start()
        except self._sd.PortAudioError as exc:
            raise AudioDeviceError(f"audio output {self.device_name!r}: cannot start ({_first_line(exc)})") from None

    def position_s(self) -> float:
        with self._lock:
            block = self._block
            consumed = self.frames_consumed
        if block is None or self._stream is None:
            return -float(self._stream.latency) if self._stream is not None else 0.0
        first, dac_time = block
        now = self._stream.time
        if dac_time > 0 and now > 0:  # never ahead of the samples PortAudio has actually taken
            return min(first / self.sample_rate + (now - dac_time), consumed / self.sample_rate)
        return consumed / self.sample_rate - float(self._stream.latency)  # host API without timing

    def stop(self) -> None:
        if self._stream is not None:
            self._stream.stop()
            self._stream.close()
            self._stream = None


def _first_line(exc: BaseException) -> str:
    lines = str(exc).strip().splitlines()
    return lines[0] if lines else type(exc).__name__


def make_clock(audio_out: str, samples: np.ndarray, sample_rate: int, *, device: int | str | None = None) -> Clock:
    """The clock for ``--audio-out``: ``device`` (PortAudio), ``none`` (software) or a ``.wav`` path.

    Raises
    ------
    AudioDeviceError
        PortAudio missing, or the device does not exist or cannot play mono float32 at ``sample_rate``.
    ConfigError
        ``audio_out`` is none of the above. (Its folder is the caller's to check, with the command's other
        outputs: :func:`singingbot.io.outputs.check_outputs`; a missing one is made when the file is written.)
    """
    if audio_out == "device":
        return PortAudioClock(samples, sample_rate, device=device)
    if audio_out == "none":
        return SoftwareClock(samples, sample_rate)
    path = Path(audio_out)
    if path.suffix.lower() != ".wav":
        raise ConfigError(f"--audio-out {audio_out!r}: expected device, none or a .wav file name")
    return WavOutClock(samples, sample_rate, path)
