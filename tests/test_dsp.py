"""singingbot.dsp gives SciPy's numbers bit for bit, on random and analytic signals."""

import warnings

import numpy as np
import pytest
import scipy.signal as ss

from singingbot.dsp import butter, find_peaks, resample_poly, sosfiltfilt
from singingbot.dsp.peaks import PeakPropertyWarning

PEAK_OPTIONS = [
    {},
    {"prominence": 0.1},
    {"prominence": 0.1, "distance": 10},
    {"distance": 3.5},
    {"distance": 1},
    {"height": 0.2, "prominence": (0.1, 1.5), "wlen": 7},
    {"height": (None, 0.5)},
    {"prominence": (0.05, None), "wlen": 20.5},
]


def _signals(rng: np.random.Generator) -> list[np.ndarray]:
    out = [np.array([]), np.array([1.0]), np.array([0.0, 1.0]), np.array([0.0, 1.0, 0.0])]
    for n in (5, 40, 400, 3000):
        out.append(rng.normal(size=n))
        out.append(np.round(rng.normal(size=n) * 2) / 2)  # many flat tops and equal heights
        out.append(np.round(3 * np.sin(np.arange(n) / 3.0)))
        out.append(rng.normal(size=n).cumsum())
    return out


def _same(a: tuple, b: tuple) -> bool:
    (pa, qa), (pb, qb) = a, b
    if not (np.array_equal(pa, pb) and pa.dtype == pb.dtype and qa.keys() == qb.keys()):
        return False
    return all(np.array_equal(qa[k], qb[k]) and qa[k].dtype == qb[k].dtype for k in qa)


@pytest.mark.parametrize("options", PEAK_OPTIONS, ids=lambda o: ",".join(o) or "none")
def test_find_peaks_equals_scipy_on_random_signals(options):
    rng = np.random.default_rng(7)
    for x in _signals(rng):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ours, theirs = find_peaks(x, **options), ss.find_peaks(x, **options)
        assert _same(ours, theirs), (len(x), options)


def test_find_peaks_analytic_cases():
    x = np.array([0.0, 2.0, 2.0, 2.0, 1.0, 3.0, 0.0, 1.0, 1.0, 0.5])
    peaks, props = find_peaks(x, prominence=0.0)
    # the flat top 1..3 counts at its middle (2); 7..8 at 7 (rounded down); the ends never count
    assert peaks.tolist() == [2, 5, 7]
    assert props["prominences"].tolist() == [1.0, 3.0, 0.5]
    assert props["left_bases"].tolist() == [0, 0, 6]
    assert props["right_bases"].tolist() == [4, 6, 9]
    # distance: the highest (5) removes 2 (3 samples away), then 7 is 2 away: removed
    assert find_peaks(x, distance=4)[0].tolist() == [5]
    assert find_peaks(x, height=2.5)[0].tolist() == [5]
    t = np.arange(1000)
    sine = np.sin(2 * np.pi * t / 100)
    assert find_peaks(sine, prominence=1.0)[0].tolist() == [25, 125, 225, 325, 425, 525, 625, 725, 825, 925]


def test_find_peaks_checks_and_warns_like_scipy():
    with pytest.raises(ValueError, match="`distance` must be greater or equal to 1"):
        find_peaks(np.zeros(5), distance=0.5)
    with pytest.raises(ValueError, match="`x` must be a 1-D array"):
        find_peaks(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="`wlen` must be larger than 1, was 1"):
        find_peaks(np.array([0.0, 1.0, 0.0]), prominence=0.1, wlen=1)
    flat_top = np.array([0.0, 1.0, 1.0, 1.0, 0.0])  # a window of 2 sees only the top: prominence 0
    with pytest.warns(PeakPropertyWarning, match="some peaks have a prominence of 0"):
        assert find_peaks(flat_top, prominence=0.0, wlen=2)[1]["prominences"].tolist() == [0.0]
    with pytest.warns(RuntimeWarning, match="some peaks have a prominence of 0"):
        ss.find_peaks(flat_top, prominence=0.0, wlen=2)


def test_butter_stored_designs_equal_scipy():
    from singingbot.dsp.sos_filter import _DESIGNS

    for order, band, btype, fs in _DESIGNS:
        ours = butter(order, list(band), btype=btype, fs=fs)
        theirs = ss.butter(order, list(band), btype=btype, fs=fs, output="sos")
        assert ours.dtype == theirs.dtype and np.array_equal(ours, theirs)
    other = butter(3, 10.0, btype="lowpass", fs=100.0)  # not stored: SciPy computes it
    assert np.array_equal(other, ss.butter(3, 10.0, btype="lowpass", fs=100.0, output="sos"))


def test_sosfiltfilt_equals_scipy():
    rng = np.random.default_rng(3)
    designs = [
        butter(2, [4.0, 8.0], btype="bandpass", fs=100.0),
        ss.butter(4, 0.2, output="sos"),
        ss.butter(1, 0.3, output="sos"),  # a first-order section: zero taps shorten the padding
    ]
    for sos in designs:
        for n in (40, 200, 3000):
            for x in (rng.normal(size=n), rng.normal(size=n).cumsum() * 100.0, np.sin(np.arange(n) / 5.0)):
                if n <= 3 * (2 * len(sos) + 1):
                    continue
                assert np.array_equal(sosfiltfilt(sos, x), ss.sosfiltfilt(sos, x)), (len(sos), n)


def test_sosfiltfilt_analytic_and_errors():
    sos = butter(2, [4.0, 8.0], btype="bandpass", fs=100.0)
    t = np.arange(2000) / 100.0
    out = sosfiltfilt(sos, np.sin(2 * np.pi * 5.7 * t) + 3.0)  # in the band (centre ~5.7 Hz), DC removed
    assert np.abs(out[200:-200] - np.sin(2 * np.pi * 5.7 * t[200:-200])).max() < 0.01
    with pytest.raises(ValueError, match="must be greater than padlen, which is 15"):
        sosfiltfilt(sos, np.zeros(15))


@pytest.mark.parametrize(
    "up, down", [(441, 160), (160, 441), (3, 2), (2, 3), (147, 160), (1, 5), (5, 1), (6, 4), (7, 7)]
)
def test_resample_poly_equals_scipy(up, down):
    rng = np.random.default_rng(up * 1000 + down)
    for n in (1, 2, 5, 100, 1234, 17001):
        x = rng.normal(size=n)
        ours, theirs = resample_poly(x, up, down), ss.resample_poly(x, up, down)
        assert ours.dtype == theirs.dtype and ours.shape == theirs.shape, n
        assert np.array_equal(ours, theirs), n


def test_resample_poly_analytic_and_errors():
    t_in = np.arange(16000) / 16000
    out = resample_poly(np.sin(2 * np.pi * 440 * t_in), 44100, 16000)  # reduced to 441 / 160
    assert out.shape == (44100,)
    t_out = np.arange(44100) / 44100
    assert np.abs(out[2000:-2000] - np.sin(2 * np.pi * 440 * t_out[2000:-2000])).max() < 1e-3
    assert np.array_equal(resample_poly(np.arange(4.0), 3, 3), np.arange(4.0))
    with pytest.raises(ValueError, match="up and down must be integers >= 1"):
        resample_poly(np.zeros(4), 0, 1)
    with pytest.raises(ValueError, match="x must be 1-D"):
        resample_poly(np.zeros((2, 2)), 2, 1)
