"""Small 1-D signal routines that give the same numbers as SciPy's, without importing ``scipy.signal``.

SciPy 1.17's ``scipy.signal`` imports ``scipy.stats`` and most of SciPy with it (1.5-3 s of start-up on a
2-core machine); the audio driver and the audio reader need only a few of its functions.

- :func:`find_peaks` (:mod:`singingbot.dsp.peaks`): ``scipy.signal.find_peaks`` for ``height``, ``distance``,
  ``prominence`` and ``wlen``.
- :func:`butter` and :func:`sosfiltfilt` (:mod:`singingbot.dsp.sos_filter`): the Butterworth designs the
  project uses, and zero-phase second-order-section filtering.
- :func:`resample_poly` (:mod:`singingbot.dsp.resample`): polyphase resampling with SciPy's default filter.

Each returns arrays bit-identical to SciPy's (``tests/test_dsp.py`` compares them on random and analytic
signals).
"""

from singingbot.dsp.peaks import find_peaks
from singingbot.dsp.resample import resample_poly
from singingbot.dsp.sos_filter import butter, sosfiltfilt

__all__ = ["butter", "find_peaks", "resample_poly", "sosfiltfilt"]
