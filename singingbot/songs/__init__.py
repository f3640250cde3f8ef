"""Offline singing synthesis (Festival singing mode, espeak-ng + WORLD vocoder) and the benchmark song corpus."""

from singingbot.songs.melody import Melody, Note, hz_to_midi, midi_to_hz, note_to_midi, syllables
from singingbot.songs.styles import BENCHMARK_STYLES, SINGING_STYLES, SingingStyle, get_singing_style
from singingbot.songs.synth import LANGUAGES, synthesize

__all__ = [
    "BENCHMARK_STYLES",
    "LANGUAGES",
    "SINGING_STYLES",
    "Melody",
    "Note",
    "SingingStyle",
    "get_singing_style",
    "hz_to_midi",
    "midi_to_hz",
    "note_to_midi",
    "syllables",
    "synthesize",
]
