"""Singing synthesis: pitch accuracy (autocorrelation f0), durations, loudness, determinism, the default song."""

import shutil
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from singingbot.errors import SongInputError
from singingbot.paths import assets_dir
from singingbot.songs import SINGING_STYLES, Melody, midi_to_hz, synthesize
from singingbot.songs.audio_ops import active_rms_dbfs
from singingbot.songs.synth import TAIL_SECONDS

HAS_FESTIVAL = shutil.which("text2wave") is not None
HAS_ESPEAK = shutil.which("espeak-ng") is not None
try:
    import pyworld  # noqa: F401

    HAS_PYWORLD = True
except ImportError:
    HAS_PYWORLD = False

needs_festival = pytest.mark.skipif(not HAS_FESTIVAL, reason="Festival (text2wave) not installed")
needs_espeak = pytest.mark.skipif(not (HAS_ESPEAK and HAS_PYWORLD), reason="espeak-ng or pyworld not installed")
ROOT = Path(__file__).resolve().parents[1]


def autocorr_f0(x: np.ndarray, sr: int, fmin: float = 70.0, fmax: float = 500.0) -> float:
    """f0 (Hz) of a steady voiced segment: normalized autocorrelation peak with parabolic interpolation."""
    x = x - x.mean()
    n = len(x)
    spec = np.fft.rfft(x * np.hanning(n), 2 * n)
    r = np.fft.irfft(np.abs(spec) ** 2)[:n]
    r /= r[0]
    lo, hi = int(sr / fmax), int(sr / fmin)
    seg = r[lo:hi]
    # first local maximum reaching 90 % of the best peak (avoids sub-octave errors)
    peaks = [i for i in range(1, len(seg) - 1) if seg[i] >= seg[i - 1] and seg[i] >= seg[i + 1]]
    k = lo + next(i for i in peaks if seg[i] >= 0.9 * seg.max())
    a, b, c = r[k - 1], r[k], r[k + 1]
    return sr / (k + 0.5 * (a - c) / (a - 2 * b + c))


def note_f0s(x: np.ndarray, sr: int, melody: Melody) -> list[tuple[float, float]]:
    """(target Hz, measured Hz) over the middle 40-80 % of each sung note."""
    out = []
    for note, t0 in zip(melody.notes, melody.onsets(), strict=True):
        if note.midi is None:
            continue
        d = note.beats * melody.seconds_per_beat
        seg = x[int((t0 + 0.4 * d) * sr) : int((t0 + 0.8 * d) * sr)]
        out.append((midi_to_hz(note.midi), autocorr_f0(seg, sr)))
    return out


def cents(measured: float, target: float) -> float:
    return 1200 * np.log2(measured / target)


@needs_festival
def test_festival_notes_within_cents_and_duration():
    # a two-syllable word included: each syllable must hold its own note for its whole duration
    mel = Melody.parse("A3:2 E3:2 C4:2 G3:2", bpm=120)  # 1 s per note
    x, sr = synthesize("a-long the road", mel, language="en", style="neutral", engine="festival")
    assert sr == 16000
    assert len(x) == round((4.0 + TAIL_SECONDS) * sr)
    for target, measured in note_f0s(x, sr, mel):
        assert abs(cents(measured, target)) < 5, (target, measured)


@needs_espeak
def test_espeak_world_notes_within_cents_and_duration():
    mel = Melody.parse("G3:1 B3:1 D4:1 G3:2", bpm=90)
    x, sr = synthesize("so la mi la", mel, language="es", style="neutral", engine="espeak", sample_rate=22050)
    assert sr == 22050
    assert len(x) == round((mel.duration + TAIL_SECONDS) * sr)
    for target, measured in note_f0s(x, sr, mel):
        assert abs(cents(measured, target)) < 3, (target, measured)


@needs_espeak
def test_style_sets_tempo_loudness_and_is_deterministic():
    mel = Melody.parse("G3:1 A3:1 B3:1 G3:1", bpm=100)
    lyr = "la lu-na sol"
    tender, sr = synthesize(lyr, mel, language="it", style="tender", seed=3)
    joyful, _ = synthesize(lyr, mel, language="it", style="joyful", seed=3)
    assert len(tender) == round((mel.duration / SINGING_STYLES["tender"].tempo_scale + TAIL_SECONDS) * sr)
    assert len(joyful) == round((mel.duration / SINGING_STYLES["joyful"].tempo_scale + TAIL_SECONDS) * sr)
    assert active_rms_dbfs(tender, sr) == pytest.approx(SINGING_STYLES["tender"].rms_dbfs, abs=1.0)
    assert active_rms_dbfs(joyful, sr) == pytest.approx(SINGING_STYLES["joyful"].rms_dbfs, abs=1.0)
    again, _ = synthesize(lyr, mel, language="it", style="tender", seed=3)
    other, _ = synthesize(lyr, mel, language="it", style="tender", seed=4)
    assert np.array_equal(tender, again)
    assert not np.array_equal(tender, other)  # the seed moves the vibrato phase
    assert np.max(np.abs(tender)) <= 1.0


def test_unsupported_inputs_name_the_problem():
    mel = Melody.parse("C4:1")
    with pytest.raises(SongInputError, match="language 'xx': expected one of"):
        synthesize("la", mel, language="xx")
    with pytest.raises(SongInputError, match="engine 'festival' sings English only, not 'de'"):
        synthesize("la", mel, language="de", engine="festival")
    with pytest.raises(SongInputError, match=r"sample rate 100 Hz: expected 8000-48000"):
        synthesize("la", mel, language="es", sample_rate=100)
    with pytest.raises(SongInputError, match="outside 50-1200 Hz"):
        synthesize("la", Melody.parse("C8:1"), language="es", engine="espeak")


def test_default_song_asset_properties():
    path = assets_dir() / "default_song.wav"
    info = sf.info(str(path))
    assert info.channels == 1 and info.samplerate == 16000
    assert 8.0 <= info.duration <= 10.0
    assert path.stat().st_size < 400 * 1024
    x, _ = sf.read(str(path), dtype="float32")
    assert -22 < active_rms_dbfs(x, 16000) < -14  # neutral style targets -18 dBFS
    # it really sings the script's melody: every note's pitch, measured mid-note, close to its target
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_default_song", ROOT / "scripts" / "make_default_song.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    devs = np.abs([cents(m, t) for t, m in note_f0s(x, 16000, Melody.parse(script.MELODY, bpm=script.BPM))])
    assert len(devs) == 21 and np.median(devs) < 3 and devs.max() < 30


@needs_festival
def test_default_song_regenerates_identically(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "song.wav"
    subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "make_default_song.py"), "-o", str(out)],
        check=True,
        capture_output=True,
    )
    new, _ = sf.read(str(out), dtype="int16")
    old, _ = sf.read(str(assets_dir() / "default_song.wav"), dtype="int16")
    assert new.shape == old.shape
    # identical here; 2 LSB of slack for another numpy/scipy build's float rounding
    assert np.max(np.abs(new.astype(int) - old.astype(int))) <= 2
