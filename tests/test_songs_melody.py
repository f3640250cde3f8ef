"""Note names, melody parsing and lyric/melody alignment (pure Python, fast)."""

import pytest

from singingbot.errors import SongInputError
from singingbot.songs import Melody, midi_to_hz, note_to_midi, syllables
from singingbot.songs.melody import check_alignment, hz_to_midi, midi_to_note, split_words
from singingbot.songs.styles import SINGING_STYLES, get_singing_style
from singingbot.songs.synth import apply_style


def test_note_names_scientific_pitch():
    assert note_to_midi("A4") == 69
    assert note_to_midi("C4") == 60
    assert note_to_midi("Bb3") == 58
    assert note_to_midi("C#5") == 73
    assert midi_to_hz(69) == pytest.approx(440.0)
    assert midi_to_hz(60) == pytest.approx(261.6256, abs=1e-3)
    assert hz_to_midi(220.0) == pytest.approx(57.0)
    assert midi_to_note(61) == "C#3" or midi_to_note(61) == "C#4"
    assert midi_to_note(61) == "C#4"


def test_bad_note_name_message():
    with pytest.raises(SongInputError, match=r"note 'H4': expected a name like 'A4'"):
        note_to_midi("H4")


def test_parse_round_trip_and_duration():
    m = Melody.parse("C4:1 E4:0.5 R:0.5 G4:2", bpm=120)
    assert m.to_text() == "C4:1 E4:0.5 R:0.5 G4:2"
    assert m.duration == pytest.approx(2.0)  # 4 beats at 0.5 s
    assert m.n_sung == 3
    assert m.onsets() == pytest.approx([0.0, 0.5, 0.75, 1.0])


def test_syllables_and_alignment():
    assert split_words("hap-py day, friend!") == [["hap", "py"], ["day"], ["friend"]]
    assert syllables("co-ra-zón al sol") == ["co", "ra", "zón", "al", "sol"]
    m = Melody.parse("C4:1 D4:1 E4:1")
    check_alignment("la la-la", m)
    with pytest.raises(SongInputError, match="lyrics have 2 syllables but the melody has 3 sung notes"):
        check_alignment("la la", m)


def test_melody_validation():
    with pytest.raises(SongInputError, match="beats 0.0 must be > 0"):
        Melody.parse("C4:0")
    with pytest.raises(SongInputError, match="expected at least one note"):
        Melody.parse("")


def test_style_lookup_and_perform():
    with pytest.raises(SongInputError, match="style 'angry': expected one of"):
        get_singing_style("angry")
    m = Melody.parse("C4:1 E4:1 G4:1", bpm=100)  # median E4 = 64
    st = SINGING_STYLES["powerful"]
    p = apply_style(m, st)
    assert p.bpm == pytest.approx(100 * st.tempo_scale)
    expected = [64 + (x - 64) * st.range_scale + st.transpose for x in (60, 64, 67)]
    assert [n.midi for n in p.notes] == pytest.approx(expected)
    # the four benchmark styles really differ in tempo, loudness and range
    names = ("tender", "joyful", "sad", "powerful")
    for attr in ("tempo_scale", "rms_dbfs", "range_scale"):
        assert len({getattr(SINGING_STYLES[s], attr) for s in names}) == 4
