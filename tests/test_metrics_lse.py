"""LSE-D / LSE-C / AV offset arithmetic, and the streamed scorer's alignment with a fixed model."""

import numpy as np
import pytest

from singingbot.metrics.lse_math import lse_from_distances, lse_scores, offset_distances


def test_scores_from_a_constructed_distance_table():
    # 4 windows x 31 offsets; column j has mean m[j]
    m = np.linspace(10.0, 12.0, 31)
    m[20] = 5.0  # minimum at j = 20 -> offset 15 - 20 = -5
    dists = np.tile(m, (4, 1))
    dists[0] += 1.0
    dists[1] -= 1.0  # means unchanged
    s = lse_from_distances(dists)
    assert s.lse_d == pytest.approx(5.0)
    assert s.av_offset == -5
    # median of the 31 means: sorted, index 15; 5.0 is the smallest, so the median is the 15th of the rest
    rest = np.sort(np.delete(m, 20))
    assert s.lse_c == pytest.approx(rest[14] - 5.0)
    assert s.n_windows == 4
    np.testing.assert_allclose(s.mean_distances, m)


def test_median_is_the_lower_middle_for_even_counts():
    dists = np.array([[4.0, 1.0, 3.0, 2.0, 6.0]])  # vshift = 2
    s = lse_from_distances(dists, vshift=2)
    assert s.lse_d == 1.0 and s.av_offset == 1
    assert s.lse_c == pytest.approx(3.0 - 1.0)  # torch.median of an odd count: 3


def test_distance_table_matches_pairwise_distance_with_zero_padding():
    rng = np.random.default_rng(0)
    v, a = rng.normal(size=(6, 4)), rng.normal(size=(6, 4))
    d = offset_distances(v, a, vshift=2)
    assert d.shape == (6, 5)
    # entry [i, j] compares video i with audio i + j - 2 (zeros outside)
    assert d[3, 4] == pytest.approx(np.linalg.norm(v[3] - a[5] + 1e-6))
    assert d[0, 0] == pytest.approx(np.linalg.norm(v[0] + 1e-6))
    assert d[5, 4] == pytest.approx(np.linalg.norm(v[5] + 1e-6))


@pytest.mark.parametrize("k", [0, 3, -4, 7])
def test_known_shift_of_constructed_embeddings(k):
    rng = np.random.default_rng(1)
    e = rng.normal(size=(80, 16))
    video = e[20:60]
    audio = e[20 - k : 60 - k]  # audio delayed by k frames: audio window i + k holds what video window i shows
    s = lse_scores(video, audio)
    assert s.av_offset == -k
    # windows whose partner lies inside the clip match exactly (up to eps); the |k| others meet zero padding
    expected = np.mean([4e-6 if 0 <= i + k < 40 else np.linalg.norm(video[i] + 1e-6) for i in range(40)])
    assert s.lse_d == pytest.approx(expected, rel=1e-9, abs=1e-9)
    assert s.lse_c > 1.0


def test_rejects_bad_shapes():
    with pytest.raises(ValueError, match="must both be"):
        offset_distances(np.zeros((3, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"\(N >= 1, 31\)"):
        lse_from_distances(np.zeros((3, 30)))


# --- streamed scorer with a fixed (hand-made) model --------------------------------------------------

torch = pytest.importorskip("torch")
pytest.importorskip("python_speech_features")


class EnergyModel(torch.nn.Module):
    """A fixed 'SyncNet': audio -> z-scored log-energy MFCC row (c0) over 20 frames; video -> z-scored mean
    brightness of each of the 5 frames, each repeated 4 times. They agree when the brightness follows the
    audio level frame by frame."""

    @staticmethod
    def _z(x):
        return (x - x.mean(dim=1, keepdim=True)) / (x.std(dim=1, keepdim=True) + 1e-6)

    def forward_aud(self, x):
        return self._z(x[:, 0, 0, :])  # (N, 20)

    def forward_lip(self, x):
        b = x.mean(dim=(1, 3, 4))  # (N, 5)
        return self._z(b.repeat_interleave(4, dim=1))


def _clip(levels, delay_frames, rng):
    """Audio whose per-25fps-frame loudness follows ``levels``, delayed by ``delay_frames`` frames."""
    levels = np.concatenate([np.full(delay_frames, levels.min()), levels])[: len(levels)] if delay_frames else levels
    noise = rng.normal(size=len(levels) * 640)
    return (np.repeat(levels, 640) * noise * 0.1).astype(np.float32)


@pytest.mark.parametrize("delay", [0, 4])
def test_scorer_recovers_a_known_audio_delay(delay):
    from singingbot.metrics.syncnet_scorer import SyncNetScorer

    rng = np.random.default_rng(2)
    n = 90
    levels = np.exp(rng.uniform(-3, 0, size=n))
    scorer = SyncNetScorer(EnergyModel())
    for k in range(n):
        scorer.add_crop(np.full((224, 224, 3), 40 + 200 * levels[k] / levels.max(), dtype=np.uint8))
    s0 = scorer.finish(_clip(levels, delay, np.random.default_rng(5)))
    assert s0.n_windows == n - 5
    assert s0.av_offset == -delay
    assert s0.lse_c > 0.5


def test_scorer_needs_six_frames():
    from singingbot.metrics.syncnet_scorer import SyncNetScorer

    scorer = SyncNetScorer(EnergyModel())
    for _ in range(5):
        scorer.add_crop(np.zeros((224, 224, 3), np.uint8))
    with pytest.raises(ValueError, match="at least 6 frames"):
        scorer.finish(np.zeros(16000, np.float32))
