"""The audio-only singing driver's pipeline: :func:`drive_audio` (see the package docstring for its stages)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from scipy.ndimage import uniform_filter1d

from singingbot.errors import AudioInputError, ConfigError
from singingbot.io.audio import AudioInfo, audio_info, iter_audio_blocks
from singingbot.progress import progress
from singingbot.sources.audio_driver.blinks import blink_curve, blink_times
from singingbot.sources.audio_driver.emotion_arc import STYLE_VA, song_arc, style_weights, va_curve
from singingbot.sources.audio_driver.features import FRAME_RATE, SR, Features, analyze
from singingbot.sources.audio_driver.head_motion import sway_head
from singingbot.sources.audio_driver.prosody import upper_face
from singingbot.sources.audio_driver.style import (
    STYLES,
    bias_weights,
    expression_presence,
    get_style,
    mixed_bias,
    mixed_gains,
)
from singingbot.sources.audio_driver.visemes import VOWELS, activity, closures, mouth_curves, reference_level
from singingbot.sources.audio_driver.visemes import vowel_posteriors as acoustic_vowels
from singingbot.tracks import BlendshapeTrack
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES

SILENCE_DB = -60.0
"""Files whose loudest 10 ms frame stays below this level (dBFS) give the rest face."""
BLOCK_SECONDS = 30.0
LYRIC_WEIGHT = 0.8
MAX_LYRICS_SECONDS = 20 * 60.0
"""Longest file ``lyrics`` alignment is run on (pocketsphinx aligns one utterance in memory)."""


def _to_rate(curve: np.ndarray, fps: float, n_out: int) -> np.ndarray:
    """100 Hz curve -> ``n_out`` samples at ``fps`` (mean over each output interval, then sampled)."""
    width = max(1, int(round(FRAME_RATE / fps)))
    smooth = uniform_filter1d(curve, size=width, mode="nearest") if width > 1 else curve
    return np.interp(np.arange(n_out) / fps, np.arange(len(curve)) / FRAME_RATE, smooth)


def _lyrics_curves(
    song: Path, lyrics: str, feat: Features, post: np.ndarray, clos: np.ndarray, quiet: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict]:
    from singingbot.sources.lyrics_alignment import align_lyrics, phone_targets

    phones, unknown = align_lyrics(song, lyrics)
    meta = {"lyrics_phones": len(phones), "lyrics_unknown_words": unknown}
    if unknown and not quiet:
        print(f"{song}: lyrics words not in the dictionary, skipped: {' '.join(unknown[:10])}", file=sys.stderr)
    if not phones:
        meta["lyrics_alignment"] = "failed (no phones aligned); audio-only visemes used"
        if not quiet:
            print(f"{song}: lyrics alignment failed; using the audio alone", file=sys.stderr)
        return post, clos, np.zeros(feat.n_frames), meta
    mix, has_vowel, lyric_closure, labio = phone_targets(phones, feat.n_frames, FRAME_RATE, VOWELS)
    mix = uniform_filter1d(mix, size=5, axis=0, mode="nearest")
    blend = np.where(has_vowel[:, None], LYRIC_WEIGHT * mix + (1 - LYRIC_WEIGHT) * post, post)
    blend /= blend.sum(axis=1, keepdims=True)
    pulse = uniform_filter1d(lyric_closure, size=5, mode="nearest")
    meta["lyrics_alignment"] = "ok"
    return blend, np.maximum(0.3 * clos, pulse), uniform_filter1d(labio, size=5, mode="nearest"), meta


def drive_audio(
    song: str | Path,
    *,
    fps: float = 30.0,
    seed: int = 0,
    style: str = "neutral",
    lyrics: str | None = None,
    arc: bool = True,
    quiet: bool = False,
) -> BlendshapeTrack:
    """Make a singing face from a song.

    Parameters
    ----------
    song : str or Path
        Any audio file soundfile or PyAV reads; stereo is mixed down, any rate is resampled.
    fps : float
        Output frame rate.
    seed : int
        Seed for the blink process and head sway; same inputs and seed give identical tracks.
    style : {"neutral", "happy", "sad", "tender", "powerful"}
        Expression style (:mod:`.style`): with ``arc`` a bias on the song's emotional arc, without it the one
        style of the whole song.
    lyrics : str, optional
        Lyrics text or a path to a text file; enables pocketsphinx forced alignment. A value that looks
        like a file name (ends .txt/.lab/.lrc, or a path without spaces) must exist.
    arc : bool
        Follow the song's emotional arc (:mod:`.emotion_arc`: per phrase valence-arousal from the vocal cues,
        mapped onto a mix of the styles). False: one fixed ``style``.
    quiet : bool
        No progress bar or warnings on stderr.

    Returns
    -------
    BlendshapeTrack
        ``round(duration * fps)`` frames; weights in [0, 1], head pose (radians, |angle| <= 0.15).
        ``metadata``: ``source``, ``source_kind`` ("audio"), ``driver``, ``seed``, ``style``, ``silent``,
        ``reference_level_db``, ``blinks`` (count), ``emotion_arc`` (per phrase: start and end s, valence,
        arousal, cues; empty without ``arc``), ``style_mix`` (mean weight per style), and lyrics fields when
        ``lyrics`` was given.

    Raises
    ------
    AudioInputError
        Missing, empty, corrupt or non-finite audio.
    ConfigError
        Unknown style, a lyrics file that does not exist, lyrics with no dictionary word, or lyrics for a
        file over 20 min.
    """
    path = Path(song)
    expression = get_style(style)
    info, lyrics = _checked_inputs(path, fps, lyrics)
    feat = _features(path, info.duration, quiet)
    n_out = max(1, int(round(info.duration * fps)))
    meta = {
        "source": str(path),
        "source_kind": "audio",
        "driver": "singingbot audio-only singing driver",
        "seed": int(seed),
        "style": style,
        "fps": fps,
    }
    peak = float(feat.level_db.max()) if feat.n_frames else -np.inf
    if peak < SILENCE_DB:
        meta.update(silent=True, reference_level_db=peak, blinks=0)
        track = BlendshapeTrack.rest(n_out, fps)
        track.metadata = meta
        return track
    ref = reference_level(feat)
    act = activity(feat, ref)
    post = acoustic_vowels(feat)
    clos = closures(feat, act)
    labio = np.zeros(feat.n_frames)
    if lyrics:
        post, clos, labio, lyric_meta = _lyrics_curves(path, lyrics, feat, post, clos, quiet)
        meta.update(lyric_meta)
    if arc:
        mix, jaw_gain, brow_gain = _arc_mix(feat, act, style, meta)
    else:
        mix = None
        jaw_gain, brow_gain = expression.jaw_gain, expression.brow_gain
        meta["emotion_arc"] = []
        meta["style_mix"] = {name: float(name == style) for name in STYLES}
    curves = mouth_curves(act, post, clos, jaw_gain=jaw_gain, f1=feat.f1, hf_ratio=feat.hf_ratio)
    curves["mouthRollLower"] = np.maximum(curves["mouthRollLower"], 0.5 * labio)
    curves["mouthUpperUpLeft"] = curves.get("mouthUpperUpLeft", 0.0) + 0.15 * labio
    curves["mouthUpperUpRight"] = curves.get("mouthUpperUpRight", 0.0) + 0.15 * labio
    upper, prosody = upper_face(feat, act, brow_gain=brow_gain)
    weights = _output_weights({**curves, **upper}, act, fps, n_out)
    act_out = _to_rate(act, fps, n_out)
    presence = _to_rate(expression_presence(act, FRAME_RATE), fps, n_out)
    if mix is None:
        weights += bias_weights(expression, presence)
    else:
        mix_out = np.stack([_to_rate(mix[:, k], fps, n_out) for k in range(mix.shape[1])], axis=1)
        weights += mixed_bias(mix_out, presence)
    n_blinks = _add_blinks(weights, info.duration, act, fps, seed)
    pose = sway_head(
        act_out, _to_rate(prosody["pitch_semitones"], fps, n_out), fps, np.random.default_rng([int(seed), 2])
    )
    meta.update(silent=False, reference_level_db=round(ref, 2), blinks=n_blinks)
    return BlendshapeTrack(np.clip(weights, 0.0, 1.0), pose, fps, None, meta)


def _checked_inputs(path: Path, fps: float, lyrics: str | None) -> tuple[AudioInfo, str | None]:
    """The song's facts and the lyrics text, after every check that can fail before the analysis."""
    if not np.isfinite(fps) or fps <= 0:
        raise ConfigError(f"fps must be a positive number, got {fps}")
    info = audio_info(path)
    if info.frames == 0:
        raise AudioInputError(f"{path}: audio has no samples")
    if lyrics:  # a mistyped file name fails here, before the analysis, not after it
        from singingbot.sources.lyrics_alignment import read_lyrics

        lyrics = read_lyrics(lyrics)
    if lyrics and info.duration > MAX_LYRICS_SECONDS:
        raise ConfigError(
            f"{path}: --lyrics alignment handles up to {MAX_LYRICS_SECONDS / 60:.0f} min of audio, this file is "
            f"{info.duration / 60:.1f} min; split it or drive it without lyrics"
        )
    return info, lyrics


def _features(path: Path, duration: float, quiet: bool) -> Features:
    """The 100 Hz features of the song, streamed in blocks of :data:`BLOCK_SECONDS`."""
    n_blocks = int(np.ceil(duration / BLOCK_SECONDS))
    blocks = progress(
        iter_audio_blocks(path, sample_rate=SR, block_seconds=BLOCK_SECONDS),
        total=n_blocks,
        desc="drive",
        quiet=quiet,
        unit="block",
    )
    return analyze(blocks)


def _arc_mix(feat: Features, act: np.ndarray, style: str, meta: dict) -> tuple[np.ndarray, float, float]:
    """The song's emotional arc as a per-frame style mix, its jaw and brow gains; the arc goes into ``meta``."""
    phrases = song_arc(feat, act)
    mix = style_weights(va_curve(phrases, feat.n_frames), bias_style=style)
    jaw_gain, brow_gain = mixed_gains(mix)
    meta["emotion_arc"] = [
        {
            "start": round(p.start / FRAME_RATE, 2),
            "end": round(p.stop / FRAME_RATE, 2),
            "valence": round(p.valence, 3),
            "arousal": round(p.arousal, 3),
            "cues": {k: round(v, 3) for k, v in p.cues.items()},
        }
        for p in phrases
    ]
    meta["style_mix"] = {name: round(float(w), 3) for name, w in zip(STYLE_VA, mix.mean(axis=0), strict=True)}
    return mix, jaw_gain, brow_gain


def _output_weights(curves: dict[str, np.ndarray], act: np.ndarray, fps: float, n_out: int) -> np.ndarray:
    """(n_out, 52) weights at ``fps`` from 100 Hz curves by ARKit name (a scalar curve is held over the song)."""
    weights = np.zeros((n_out, len(ARKIT_NAMES)))
    for name, curve in curves.items():
        weights[:, ARKIT_INDEX[name]] += _to_rate(np.broadcast_to(curve, act.shape), fps, n_out)
    return weights


def _add_blinks(weights: np.ndarray, duration: float, act: np.ndarray, fps: float, seed: int) -> int:
    """Close both eyes at seeded blink times (and relax ``eyeWide`` meanwhile), in place; returns the count."""
    blinks = blink_times(duration, act, np.random.default_rng([int(seed), 1]))
    blink = blink_curve(blinks, len(weights), fps)
    for side in ("Left", "Right"):
        weights[:, ARKIT_INDEX[f"eyeBlink{side}"]] = np.maximum(weights[:, ARKIT_INDEX[f"eyeBlink{side}"]], blink)
        weights[:, ARKIT_INDEX[f"eyeWide{side}"]] *= 1 - blink
    return len(blinks)
