"""Benchmark song corpus: N short sung clips across languages and styles, with a manifest.

Clip ``i`` gets language ``languages[i % L]`` and style ``styles[(i // L) % S]``, and its own random stream
``SeedSequence([seed, i])`` for lyrics window, tonic, rhythm, contour and duration, so any clip can be rebuilt
alone and the corpus is identical for the same arguments.
"""

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from singingbot.errors import SongInputError
from singingbot.io.audio import write_wav
from singingbot.io.outputs import atomic_output, write_text
from singingbot.progress import progress
from singingbot.songs.lyrics import LYRICS
from singingbot.songs.melody import Melody, Note, split_words
from singingbot.songs.styles import BENCHMARK_STYLES, get_singing_style
from singingbot.songs.synth import (
    TAIL_SECONDS,
    apply_style,
    check_sample_rate,
    choose_engine,
    melody_note_events,
    synthesize,
)

BASE_BPM = 140.0
MAJOR = (0, 2, 4, 5, 7, 9, 11)
MINOR = (0, 2, 3, 5, 7, 8, 10)
DURATION_RANGE = (3.2, 3.8)  # seconds, including the 0.15 s tail
MANIFEST_FIELDS = ("file", "language", "style", "lyrics", "notes", "duration")


@dataclass(frozen=True)
class ClipSpec:
    """Everything needed to sing one clip (the score before the style is applied)."""

    index: int
    language: str
    style: str
    lyrics: str
    melody: str
    bpm: float
    seed: int


def _lyrics_window(language: str, n_syll: int, rng: np.random.Generator) -> str:
    """Consecutive words of the language's text, from the start of a random line (wrapping), holding
    ``n_syll`` syllables, or fewer when the next word would overshoot."""
    lines = [split_words(line) for line in LYRICS[language].split(",")]
    words = [w for line in lines for w in line]
    line_starts = np.cumsum([0] + [len(line) for line in lines[:-1]])
    start = int(line_starts[int(rng.integers(len(line_starts)))])
    out, count, i = [], 0, start
    while True:
        w = words[i % len(words)]
        if count + len(w) > n_syll and out:
            break
        out.append("-".join(w))
        count += len(w)
        i += 1
        if count >= n_syll:
            break
    return " ".join(out)


def clip_spec(index: int, language: str, style: str, seed: int) -> ClipSpec:
    """Draw the score of clip ``index`` (deterministic in ``seed`` and ``index``)."""
    if language not in LYRICS:
        raise SongInputError(f"corpus language {language!r}: expected one of {', '.join(LYRICS)}")
    st = get_singing_style(style)
    rng = np.random.default_rng(np.random.SeedSequence([seed, index]))
    target = float(rng.uniform(*DURATION_RANGE)) - TAIL_SECONDS
    bpm = BASE_BPM * st.tempo_scale
    mean_beats = 0.875  # expectation of the rhythm choices below
    n_syll = max(4, int(round(target / (mean_beats * 60.0 / bpm))) - 1)
    lyrics = _lyrics_window(language, n_syll, rng)
    n = len([s for w in split_words(lyrics) for s in w])
    beats = rng.choice([0.5, 0.5, 1.0, 1.0, 1.0, 1.5], size=n).astype(float)
    beats[-1] = 2.0
    scale = MINOR if st.mode == "minor" else MAJOR
    tonic = int(rng.integers(50, 56))  # D3..G3: comfortable for the male voices
    degree, degrees = 0, []
    for _ in range(n):
        degrees.append(degree)
        degree = int(np.clip(degree + rng.choice([-2, -1, -1, 0, 1, 1, 2]), -2, 7))
    degrees[-1] = 0 if degrees[-2] <= 4 else 7  # end on the tonic
    midis = [tonic + 12 * (d // 7) + scale[d % 7] for d in degrees]
    melody = Melody(tuple(Note(float(m), float(b)) for m, b in zip(midis, beats, strict=True)), 60.0)
    # score bpm chosen so that the performed clip lasts exactly `target` seconds
    score_bpm = sum(beats) * 60.0 / target / st.tempo_scale
    return ClipSpec(index, language, st.name, lyrics, melody.to_text(), round(score_bpm, 6), seed)


def corpus_specs(
    n: int, *, seed: int = 0, languages: tuple[str, ...] = tuple(LYRICS), styles: tuple[str, ...] = BENCHMARK_STYLES
) -> list[ClipSpec]:
    """Scores for ``n`` clips cycling through languages, then styles."""
    if n < 1:
        raise SongInputError(f"--n {n}: expected at least 1 clip")
    if not languages or not styles:
        raise SongInputError("corpus: expected at least one language and one style")
    L, S = len(languages), len(styles)
    return [clip_spec(i, languages[i % L], styles[(i // L) % S], seed) for i in range(n)]


def render_clip(spec: ClipSpec, out_dir: Path, sample_rate: int = 16000) -> dict:
    """Sing one clip into ``out_dir`` and return its manifest row."""
    melody = Melody.parse(spec.melody, bpm=spec.bpm)
    x, sr = synthesize(
        spec.lyrics,
        melody,
        language=spec.language,
        style=spec.style,
        seed=spec.seed * 100003 + spec.index,
        sample_rate=sample_rate,
    )
    name = f"clip_{spec.index:03d}_{spec.language}_{spec.style}.wav"
    write_wav(out_dir / name, x, sr)
    played = apply_style(melody, get_singing_style(spec.style))
    starts = played.onsets()
    notes = [
        [None if hz is None else round(hz, 3), round(t0, 4), round(d, 4)]
        for (hz, d), t0 in zip(melody_note_events(played), starts, strict=True)
    ]
    return {
        "file": name,
        "language": spec.language,
        "style": spec.style,
        "lyrics": spec.lyrics,
        "notes": notes,
        "duration": round(len(x) / sr, 4),
        "sample_rate": sr,
        "engine": choose_engine(spec.language, "auto"),
        "score": spec.melody,
        "score_bpm": spec.bpm,
        "performed_bpm": round(played.bpm, 4),
        "seed": spec.seed,
        "index": spec.index,
    }


def write_corpus_manifest(rows: list[dict], out_dir: Path) -> None:
    """Write ``manifest.json`` (full rows) and ``manifest.csv`` (file, language, style, lyrics, notes, duration;
    notes as ``hz@start+seconds`` separated by spaces, ``R`` for rests)."""
    write_text(out_dir / "manifest.json", json.dumps({"clips": rows}, indent=1, ensure_ascii=False) + "\n")
    with atomic_output(out_dir / "manifest.csv") as tmp, open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(MANIFEST_FIELDS)
        for r in rows:
            notes = " ".join(f"{'R' if hz is None else hz}@{t0}+{d}" for hz, t0, d in r["notes"])
            w.writerow([r["file"], r["language"], r["style"], r["lyrics"], notes, r["duration"]])


def build_corpus(
    n: int,
    out_dir: str | Path,
    *,
    seed: int = 0,
    languages: tuple[str, ...] = tuple(LYRICS),
    styles: tuple[str, ...] = BENCHMARK_STYLES,
    sample_rate: int = 16000,
    quiet: bool = False,
) -> list[dict]:
    """Sing ``n`` clips into ``out_dir`` and write the manifest; returns the manifest rows."""
    check_sample_rate(sample_rate)  # before the folder and the progress bar: one clean line on error
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    specs = corpus_specs(n, seed=seed, languages=languages, styles=styles)
    rows = [
        render_clip(s, out, sample_rate)
        for s in progress(specs, total=len(specs), desc="songs", quiet=quiet, unit="clip")
    ]
    write_corpus_manifest(rows, out)
    return rows
