"""Offline singing synthesis (Festival singing mode, espeak-ng + WORLD vocoder) and the benchmark song corpus."""

from singingbot.songs.melody import Melody, Note, hz_to_midi, midi_to_hz, note_to_midi, syllables
from singingbot.songs.styles import BENCHMARK_STYLES, STYLES, Style, get_style
from singingbot.songs.synth import LANGUAGES, synthesize

__all__ = [
    "BENCHMARK_STYLES",
    "LANGUAGES",
    "STYLES",
    "Melody",
    "Note",
    "Style",
    "get_style",
    "hz_to_midi",
    "midi_to_hz",
    "note_to_midi",
    "syllables",
    "synthesize",
]
