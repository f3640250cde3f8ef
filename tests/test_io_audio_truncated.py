"""A truncated song (header 9.15 s, 3 s of samples) is used with the samples present, and said once."""

import numpy as np
import pytest
import soundfile as sf

from singingbot.io import audio as audio_io
from singingbot.io.audio import audio_info, declared_wav_frames, load_audio, write_wav

SR = 16000


@pytest.fixture(autouse=True)
def _fresh_warnings(monkeypatch):
    monkeypatch.setattr(audio_io, "_TRUNCATION_SAID", set())


def song(path, seconds=9.15):
    t = np.arange(int(seconds * SR)) / SR
    write_wav(path, (0.3 * np.sin(2 * np.pi * 220 * t) * (np.sin(2 * np.pi * 2 * t) > 0)).astype(np.float32), SR)
    return path


def truncated_wav(tmp_path, seconds=3.0):
    full = song(tmp_path / "full.wav")
    data = full.read_bytes()
    cut = tmp_path / "cut.wav"
    cut.write_bytes(data[: 44 + int(seconds * SR) * 2])  # 16-bit mono: 2 bytes a frame after a 44-byte header
    return cut


def test_truncated_wav_is_used_with_its_real_length_and_said_once(tmp_path, capsys):
    cut = truncated_wav(tmp_path)
    assert declared_wav_frames(cut) == 146400 and declared_wav_frames(tmp_path / "full.wav") == 146400
    info = audio_info(cut)
    samples = load_audio(cut, sample_rate=8000)
    assert info.duration == pytest.approx(3.0) and len(samples) == 24000
    assert capsys.readouterr().err == (
        f"{cut}: warning: the header says 9.15 s of audio but the file holds 3.00 s (truncated?); "
        "using the 3.00 s present\n"
    )


def test_complete_and_streamed_wavs_say_nothing(tmp_path, capsys):
    full = song(tmp_path / "full.wav")
    streamed = tmp_path / "streamed.wav"  # a streaming writer leaves 0xFFFFFFFF as the data size
    data = bytearray(full.read_bytes())
    data[40:44] = (0xFFFFFFFF).to_bytes(4, "little")
    streamed.write_bytes(bytes(data))
    assert audio_info(full).duration == pytest.approx(9.15) and audio_info(streamed).duration == pytest.approx(9.15)
    assert declared_wav_frames(streamed) is None
    assert len(load_audio(full)) == len(load_audio(streamed)) == 146400
    assert capsys.readouterr().err == ""


def test_truncated_flac_decodes_what_is_there_and_says_so(tmp_path, capsys):
    t = np.arange(int(9.15 * SR)) / SR
    sf.write(tmp_path / "full.flac", (0.3 * np.sin(2 * np.pi * 220 * t)).astype(np.float32), SR)
    data = (tmp_path / "full.flac").read_bytes()
    cut = tmp_path / "cut.flac"
    cut.write_bytes(data[: len(data) // 3])
    info = audio_info(cut)  # the FLAC header says 9.15 s: the real length comes from decoding
    samples = load_audio(cut, sample_rate=SR)
    err = capsys.readouterr().err
    assert 2.0 < len(samples) / SR < 4.0 and info.frames == len(samples)
    assert err == (
        f"{cut}: warning: the header says 9.15 s of audio but the file holds {len(samples) / SR:.2f} s "
        f"(truncated?); using the {len(samples) / SR:.2f} s present\n"
    )
    np.testing.assert_allclose(samples[:SR], 0.3 * np.sin(2 * np.pi * 220 * t[:SR]), atol=1e-3)


def test_a_complete_flac_is_not_decoded_by_audio_info(tmp_path, capsys, monkeypatch):
    t = np.arange(int(2.0 * SR)) / SR
    sf.write(tmp_path / "ok.flac", (0.3 * np.sin(2 * np.pi * 220 * t)).astype(np.float32), SR)
    monkeypatch.setattr(audio_io, "_decode_with_av", lambda path: pytest.fail("decoded a complete FLAC"))
    assert audio_info(tmp_path / "ok.flac").frames == len(t)
    assert capsys.readouterr().err == ""


def test_drive_on_a_truncated_song_makes_a_3s_track_and_says_why(tmp_path, capsys):
    pytest.importorskip("singingbot.sources.audio_driver")
    from singingbot.cli import main
    from singingbot.tracks import read_blendshape_csv

    cut = truncated_wav(tmp_path)
    assert main(["drive", str(cut), "-o", str(tmp_path / "t.csv"), "--quiet"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err == [
        f"{cut}: warning: the header says 9.15 s of audio but the file holds 3.00 s (truncated?); using the 3.00 s present"
    ]
    assert read_blendshape_csv(tmp_path / "t.csv").n_frames == 90
