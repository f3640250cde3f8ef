"""eval streams the song (:class:`SongAudio`): the envelope and SyncNet's MFCCs from blocks equal those of the
whole song (exactly for a 16 kHz file; within the resampler's noise otherwise), and memory does not grow with
the song."""

import tracemalloc

import numpy as np
import pytest
import soundfile as sf

from singingbot.io.audio import load_audio
from singingbot.metrics.envelope_sync_math import audio_envelope
from singingbot.metrics.mfcc import syncnet_mfcc
from singingbot.metrics.plugins.envelope_sync import EnvelopeSyncScore
from singingbot.metrics.song_audio import SongAudio

SR = 16000


def _song(seconds: float, seed: int = 0) -> np.ndarray:
    """A sung-like tone with pauses and noise, float32 in [-1, 1]."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(seconds * SR)) / SR
    f = 220 + 110 * (np.floor(t / 0.5) % 2)
    x = 0.3 * np.sin(2 * np.pi * np.cumsum(f) / SR) * (np.sin(2 * np.pi * 0.7 * t) > -0.3)
    return (x + 0.01 * rng.standard_normal(len(t))).astype(np.float32)


def _blocks(x: np.ndarray, sizes: list[int]):
    start = 0
    while start < len(x):
        for n in sizes:
            yield x[start : start + n]
            start += n


@pytest.mark.parametrize("sizes", [[160000], [7], [641, 1999, 10], [len(_song(3.3))]])
def test_envelope_from_blocks_equals_the_whole_song(sizes):
    x = _song(3.3)
    song = SongAudio.from_blocks(_blocks(x, sizes), path=None)
    assert song.n_samples == len(x)
    for n_frames in (82, 83, 90, 40):  # the song's frames, one more, past its end, fewer
        np.testing.assert_array_equal(song.envelope(n_frames), audio_envelope(x, SR, n_frames))


@pytest.mark.parametrize("seconds", [0.01, 0.0351, 2.0, 3.3])
def test_mfcc_from_blocks_equals_syncnet_mfcc(seconds):
    x = _song(seconds, seed=1)
    song = SongAudio.from_blocks(_blocks(x, [1000, 333, 4001]), path=None, mfcc=True)
    want = syncnet_mfcc(x).astype(np.float32)
    assert song.mfcc.shape == want.shape
    np.testing.assert_array_equal(song.mfcc, want)


def test_read_a_16k_wav_equals_load_audio_exactly(tmp_path):
    path = tmp_path / "song.wav"
    sf.write(path, _song(25.0), SR, subtype="PCM_16")  # longer than one 10 s block
    whole = load_audio(path)
    song = SongAudio.read(path, mfcc=True)
    n = int(np.ceil(len(whole) / 640))
    assert song.n_samples == len(whole) and song.duration_s == pytest.approx(25.0)
    np.testing.assert_array_equal(song.envelope(n), audio_envelope(whole, SR, n))
    np.testing.assert_array_equal(song.mfcc, syncnet_mfcc(whole).astype(np.float32))


def test_read_a_44k_wav_matches_within_the_resampler_noise(tmp_path):
    path = tmp_path / "song44.wav"
    x = _song(25.0)
    t = np.arange(int(25.0 * 44100)) / 44100
    sf.write(path, np.interp(t, np.arange(len(x)) / SR, x).astype(np.float32), 44100, subtype="FLOAT")
    whole = load_audio(path)
    song = SongAudio.read(path)
    n = int(np.ceil(len(whole) / 640))
    assert song.n_samples == len(whole)
    np.testing.assert_allclose(song.envelope(n), audio_envelope(whole, SR, n), atol=1e-4)


def test_envelope_sync_is_the_same_from_samples_or_streamed():
    """The metric's result (old: the whole song; new: SongAudio) on a short song with a mouth that follows it."""
    x = _song(4.0)
    env = audio_envelope(x, SR, 100)
    results = []
    for audio in (x, SongAudio.from_samples(x)):
        m = EnvelopeSyncScore.__new__(EnvelopeSyncScore)
        m.mouth = list(0.02 + 0.1 * np.roll(env, 2))
        results.append(m.finish(audio))
    old, new = results
    assert old.correlation is not None and old.offset == 2
    assert (new.correlation, new.offset, new.confidence, new.correlation_at_zero) == (
        old.correlation,
        old.offset,
        old.confidence,
        old.correlation_at_zero,
    )


def _peak_bytes(path) -> int:
    tracemalloc.start()
    try:
        SongAudio.read(path)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_streaming_memory_does_not_grow_with_the_song(tmp_path):
    """Peak traced memory for 60 s vs 20 s of song: the features (16 B a 40 ms frame) grow, the song does not."""
    short, long = tmp_path / "short.wav", tmp_path / "long.wav"
    sf.write(short, _song(20.0), SR, subtype="PCM_16")
    sf.write(long, _song(60.0), SR, subtype="PCM_16")
    growth = _peak_bytes(long) - _peak_bytes(short)
    whole_song_growth = 40 * SR * 4  # float32 samples of the 40 s more: 2.56 MB
    assert growth < 0.1 * whole_song_growth, growth


def test_lse_from_streamed_mfcc_equals_lse_from_the_song():
    """The LSE scorer on SongAudio's MFCCs gives the numbers it gives on the whole song (a hand-made model)."""
    pytest.importorskip("torch")
    pytest.importorskip("python_speech_features")
    from test_metrics_lse import EnergyModel, _clip

    from singingbot.metrics.syncnet_scorer import SyncNetScorer

    rng = np.random.default_rng(2)
    levels = np.exp(rng.uniform(-3, 0, size=60))
    audio = _clip(levels, 3, np.random.default_rng(5))
    scores = []
    for song in (audio, SongAudio.from_blocks(_blocks(audio, [16000]), path=None, mfcc=True)):
        scorer = SyncNetScorer(EnergyModel())
        for k in range(len(levels)):
            scorer.add_crop(np.full((224, 224, 3), 40 + 200 * levels[k] / levels.max(), dtype=np.uint8))
        scores.append(scorer.finish(song) if isinstance(song, np.ndarray) else scorer.finish_mfcc(song.mfcc, len(song)))
    old, new = scores
    assert old.av_offset == -3
    assert (new.lse_d, new.lse_c, new.av_offset, new.n_windows) == (old.lse_d, old.lse_c, old.av_offset, old.n_windows)
