"""The audio-only singing driver: a song -> a singing face (BlendshapeTrack), on a CPU, without network.

Designed for singing rather than speech (long sustained vowels, vibrato, high notes, accompaniment
bleed): levels are relative to the song's own loud level, vowel shape is held through consonants and
sustained notes, pitch tracking covers 70-1000 Hz, and vibrato drives expression instead of the jaw.

Pipeline (modules of this package):

1. :mod:`.features`: 100 Hz level, periodicity/f0, LPC formants F1/F2, spectral shape, flux,
   streamed block by block (memory bounded; an hour of audio keeps ~25 MB of features).
2. :mod:`.visemes`: activity -> jawOpen with attack 25 ms / release 70 ms; vowel posteriors over
   /a e i o u/ -> mouthFunnel / mouthPucker / mouthStretch / mouthSmile / mouthLowerDown; lip
   closures (mouthClose / mouthPress / mouthRoll) where :mod:`.closure_detector` hears a bilabial.
3. :mod:`singingbot.sources.lyrics_alignment` (only with ``lyrics``): pocketsphinx forced alignment;
   aligned vowels replace 80 % of the acoustic vowel guess, aligned P/B/M force full closures and F/V
   tuck the lower lip; acoustic closures are then kept at 30 % strength.
4. :mod:`.prosody`: pitch height, loudness and vibrato -> brows and eye opening.
5. :mod:`.blinks`, :mod:`.head_motion`: seeded blinks and small phrase-driven head motion.
6. :mod:`.emotion_arc`, :mod:`.style`: the song's valence-arousal per phrase -> a mix of expression styles
   (EMFACS prototypes), held over phrases, with their jaw and brow gains.

Curves are computed at 100 Hz and brought to ``fps`` by averaging over each output frame's interval
and sampling at the frame time. Output frame k is at ``k / fps`` s; there are ``round(duration * fps)``
frames (at least 1).

Silence: if the whole file stays below -60 dBFS the result is the rest face (all weights 0, head still,
no blinks) and ``metadata["silent"]`` is True. Stereo is averaged to mono and any sample rate is
resampled to 16 kHz (:mod:`singingbot.io.audio`); an 8 kHz file has no energy above 4 kHz, so its lip
closures rely on level dips alone.
"""

from singingbot.sources.audio_driver.driver import SILENCE_DB, drive_audio

__all__ = ["SILENCE_DB", "drive_audio"]
