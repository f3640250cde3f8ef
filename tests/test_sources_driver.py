"""Audio-only singing driver: analytic signals, synthesized singing, bad inputs, determinism, emotion."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from singingbot.cli import main as cli_main
from singingbot.errors import AudioInputError, ConfigError
from singingbot.sources import drive_audio
from singingbot.sources.audio_driver import visemes
from singingbot.sources.audio_driver.blinks import blink_curve, blink_profile, blink_times
from singingbot.sources.audio_driver.features import analyze
from singingbot.sources.audio_driver.prosody import pitch_semitones, vibrato_extent
from singingbot.sources.audio_driver.visemes import centred_follow, follow, vowel_posteriors
from singingbot.tracks import read_blendshape_csv

SR = 16000
FORMANTS = {"a": (750, 1200, 2600), "i": (300, 2300, 3000), "u": (330, 850, 2300)}


def synth_vowel(vowel: str, f0: float, seconds: float, sr: int = SR, vibrato_cents: float = 0.0) -> np.ndarray:
    """Source-filter vowel: a glottal-like pulse train (with optional 5.5 Hz vibrato) through 3 resonators."""
    from scipy.signal import lfilter

    t = np.arange(int(seconds * sr)) / sr
    f = f0 * 2 ** (vibrato_cents / 1200 * np.sin(2 * np.pi * 5.5 * t))
    phase = np.cumsum(f) / sr
    src = np.diff(np.floor(phase), prepend=0.0)  # one impulse per period
    src = lfilter([1.0], [1.0, -0.95], src)  # spectral tilt
    y = src
    for fc, bw in zip(FORMANTS[vowel], (80, 100, 150), strict=True):
        r = np.exp(-np.pi * bw / sr)
        y = lfilter([1 - r], [1, -2 * r * np.cos(2 * np.pi * fc / sr), r * r], y)
    y = y / np.abs(y).max() * 0.5
    ramp = np.minimum(1, np.minimum(t, t[-1] - t) / 0.03)
    return (y * ramp).astype(np.float32)


def write(path: Path, x: np.ndarray, sr: int = SR) -> Path:
    sf.write(str(path), x, sr, subtype="PCM_16")
    return path


@pytest.fixture(scope="module")
def vowel_song(tmp_path_factory) -> tuple[Path, dict]:
    """/a/ /i/ /u/ /a/ sung at 220-440 Hz with vibrato, 0.3 s pauses; returns the file and vowel spans."""
    parts, spans, t = [], {}, 0.0
    for k, (v, f0) in enumerate([("a", 220), ("i", 330), ("u", 262), ("a", 440)]):
        parts.append(np.zeros(int(0.3 * SR), np.float32))
        t += 0.3
        parts.append(synth_vowel(v, f0, 1.2, vibrato_cents=40))
        spans[f"{v}{k}"] = (t + 0.15, t + 1.05)
        t += 1.2
    parts.append(np.zeros(int(0.3 * SR), np.float32))
    return write(tmp_path_factory.mktemp("vowels") / "vowels.wav", np.concatenate(parts)), spans


def means(track, span, names):
    a, b = (int(round(s * track.fps)) for s in span)
    return {n: float(track.channel(n)[a:b].mean()) for n in names}


# --- analytic building blocks -------------------------------------------------------------------------------


def test_pitch_tracking_of_sung_vowels():
    for f0 in (110.0, 262.0, 523.0, 880.0):
        feat = analyze([synth_vowel("a", f0, 1.0)])
        mid = feat.f0[20:80]
        assert np.isfinite(mid).all()
        np.testing.assert_allclose(np.median(mid), f0, rtol=0.01)


def test_formants_of_synthetic_vowels():
    for vowel, (f1, f2, _) in FORMANTS.items():
        feat = analyze([synth_vowel(vowel, 140.0, 1.0)])
        assert np.nanmedian(feat.f1[20:80]) == pytest.approx(f1, rel=0.15)
        assert np.nanmedian(feat.f2[20:80]) == pytest.approx(f2, rel=0.15)
        post = vowel_posteriors(feat)[20:80].mean(axis=0)
        assert "aeiou"[int(np.argmax(post))] == vowel


def test_vibrato_extent_is_measured():
    feat = analyze([synth_vowel("a", 262.0, 2.0, vibrato_cents=50.0)])
    vib = vibrato_extent(pitch_semitones(feat), feat.voiced)
    assert np.median(vib[60:140]) == pytest.approx(50.0, rel=0.25)
    flat = analyze([synth_vowel("a", 262.0, 2.0)])
    assert np.median(vibrato_extent(pitch_semitones(flat), flat.voiced)[60:140]) < 5.0


def test_follow_attack_and_release():
    step = np.r_[np.zeros(10), np.ones(50), np.zeros(50)]
    y = follow(step, attack_s=0.025, release_s=0.07)
    # one time constant after the step the follower has covered 1 - 1/e of it (100 Hz frames)
    assert y[10 + 2] == pytest.approx(1 - np.exp(-3 / 2.5), abs=0.01)
    assert y[60 + 6] == pytest.approx(y[59] * np.exp(-7 / 7), abs=0.01)


def test_centred_follow_has_no_lag():
    step = np.r_[np.zeros(100), np.ones(100), np.zeros(100)]
    y = centred_follow(step)
    # half height is crossed between the last frame before each edge and the first after it (a causal follower:
    # attack x ln 2 = 17 ms late on the rise, release x ln 2 = 49 ms late on the fall, in 10 ms frames)
    assert y[99] < 0.5 < y[100] and y[199] > 0.5 > y[200]
    assert y[150] == pytest.approx(1.0, abs=0.001)
    assert y[99] + y[100] == pytest.approx(1.0, abs=0.01) and y[199] + y[200] == pytest.approx(1.0, abs=0.01)
    causal = follow(step)
    assert np.flatnonzero(causal >= 0.5)[0] == 101 and np.flatnonzero(causal[200:] < 0.5)[0] == 4
    pulse = np.r_[np.zeros(100), np.ones(6), np.zeros(100)]  # a 60 ms vowel, frames 100-105
    assert np.argmax(centred_follow(pulse)) == 103 and np.argmax(follow(pulse)) == 105
    shut = centred_follow(step, forward_target=np.zeros_like(step))
    np.testing.assert_allclose(shut, centred_follow(step) - 0.5 * follow(step), atol=1e-12)  # forward half only


def test_jaw_does_not_reopen_after_a_phrase_final_closure():
    """A phrase ending on m: the lips shut over frames 70-80, then silence. Before the closure shut the follower's
    memory, the jaw popped back open to 0.46 as the closure's edge faded (a peak in the pause)."""
    n = 140
    act = np.zeros(n)
    act[20:80] = 1.0
    post = np.zeros((n, 5))
    post[:, 0] = 1.0
    frames = np.arange(n)
    sigma = visemes.CLOSURE_WIDTH_S * 100 / 2.355
    closure = np.exp(-0.5 * (np.maximum(np.maximum(70 - frames, frames - 80), 0) / sigma) ** 2)
    jaw = visemes.mouth_curves(act, post, closure)["jawOpen"]
    assert jaw[40:60].min() > 0.9
    assert jaw[76:].max() < 0.08  # measured 0.061 (the in-phrase floor fading out)


def _one_candidate_closure(monkeypatch, score: float) -> np.ndarray:
    """visemes.closures() on 100 frames of steady singing with one closure candidate at frame 50 (span 48-52)
    whose discriminant score is ``score``; the detector's stages are replaced by those fixed answers."""
    from singingbot.sources.audio_driver.features import Features

    n = 100
    feat = Features(*(np.zeros(n) for _ in range(8)), np.zeros((n, 16), np.float32))
    at = np.array([50])
    monkeypatch.setattr(visemes, "closure_curves", lambda f: None)
    monkeypatch.setattr(
        visemes, "candidate_dips", lambda f, a, curves=None: (at, np.array([6.0]), np.array([-20.0]), np.ones(1))
    )
    monkeypatch.setattr(visemes, "descriptors", lambda f, i, p, curves=None: np.zeros((len(i), 1)))
    monkeypatch.setattr(visemes, "bilabial_scores", lambda x: np.full(len(x), score))
    monkeypatch.setattr(visemes, "closure_spans", lambda f, i, curves=None: (i - 2, i + 2))
    return visemes.closures(feat, np.ones(n))


def test_a_candidate_the_discriminant_calls_bilabial_shuts_the_lips(monkeypatch):
    """Score > 0 (the discriminant's boundary) closes the lips: the benchmark counts lips shut from a lip channel
    of 0.3, i.e. closure strength 0.6 (mouthPress 0.5 x strength). The 30 ms edges leave the lips open again 30 ms
    past the closure's span (40 ms edges left 0.13 there, enough to shut the middle of a short vowel)."""
    weak = _one_candidate_closure(monkeypatch, 0.05)
    assert weak[48:53].min() == pytest.approx(0.62, abs=1e-9)  # 0.6 + 0.4 * 0.05
    assert 0.5 * weak[48:53].min() >= 0.3
    assert weak[55] < 0.04 and weak[45] < 0.04  # exp(-0.5 (3 / 1.27)^2) x 0.62 = 0.038
    assert weak[0] == 0.0 and weak[99] == 0.0
    assert _one_candidate_closure(monkeypatch, -0.05).max() == 0.0  # under the boundary: no closure


def test_blink_process():
    prof = blink_profile(100.0)
    assert prof.max() == pytest.approx(1.0, abs=0.01) and len(prof) == 27
    rng = np.random.default_rng(3)
    times = blink_times(600.0, np.zeros(60000), rng)
    assert 600 / 3.5 * 0.8 < len(times) < 600 / 3.5 * 1.2
    assert np.diff(times).min() >= 0.8
    curve = blink_curve(np.array([1.0]), 90, 30.0)
    assert curve.max() > 0.9 and np.count_nonzero(curve) <= 9


# --- the driver on sung vowels ------------------------------------------------------------------------------


def test_sung_vowels_give_different_mouth_shapes(vowel_song):
    path, spans = vowel_song
    track = drive_audio(path, quiet=True)
    names = ["jawOpen", "mouthFunnel", "mouthPucker", "mouthStretchLeft", "mouthSmileLeft"]
    m = {k: means(track, s, names) for k, s in spans.items()}
    for a in ("a0", "a3"):
        assert m[a]["jawOpen"] > max(m["i1"]["jawOpen"], m["u2"]["jawOpen"]) + 0.2
    assert m["i1"]["mouthStretchLeft"] > max(m["a0"]["mouthStretchLeft"], m["u2"]["mouthStretchLeft"]) + 0.2
    assert m["i1"]["mouthSmileLeft"] > max(m["a0"]["mouthSmileLeft"], m["u2"]["mouthSmileLeft"]) + 0.15
    assert m["u2"]["mouthPucker"] > max(m["a0"]["mouthPucker"], m["i1"]["mouthPucker"]) + 0.3
    # pauses: mouth back near rest
    assert track.channel("jawOpen")[: int(0.2 * 30)].max() < 0.05


def test_high_notes_raise_brows(vowel_song):
    path, spans = vowel_song
    track = drive_audio(path, arc=False, quiet=True)  # prosody alone: the arc adds its own brows (sad: AU 1)
    brow = {k: means(track, s, ["browInnerUp"])["browInnerUp"] for k, s in spans.items()}
    assert brow["a3"] > brow["a0"] + 0.2  # 440 Hz vs 220 Hz


def test_closure_at_a_bilabial_like_gap_not_at_a_fricative(tmp_path):
    rng = np.random.default_rng(0)
    v = synth_vowel("a", 200.0, 0.5)
    hiss = rng.standard_normal(int(0.08 * SR)).astype(np.float32)
    from scipy.signal import butter, sosfilt

    s_noise = sosfilt(butter(4, 4500, "highpass", fs=SR, output="sos"), hiss).astype(np.float32) * 0.3
    murmur = synth_vowel("u", 200.0, 0.08) * 0.02  # a quiet, low, voiced closure like /m/ or /b/
    bilabial = write(tmp_path / "ama.wav", np.concatenate([v, murmur, v]))
    fricative = write(tmp_path / "asa.wav", np.concatenate([v, s_noise, v]))
    mid = slice(int(0.45 * 30), int(0.65 * 30))
    press_b = drive_audio(bilabial, quiet=True).channel("mouthPressLeft")[mid].max()
    press_f = drive_audio(fricative, quiet=True).channel("mouthPressLeft")[mid].max()
    assert press_b > 0.3
    assert press_f < 0.05


# --- determinism and options --------------------------------------------------------------------------------


def test_deterministic_with_seed(vowel_song):
    path, _ = vowel_song
    a = drive_audio(path, seed=7, quiet=True)
    b = drive_audio(path, seed=7, quiet=True)
    c = drive_audio(path, seed=8, quiet=True)
    np.testing.assert_array_equal(a.weights, b.weights)
    np.testing.assert_array_equal(a.head_pose, b.head_pose)
    assert not np.array_equal(a.head_pose, c.head_pose)
    assert np.abs(a.head_pose).max() <= 0.15
    assert a.metadata["seed"] == 7 and a.metadata["source_kind"] == "audio"


def test_one_style_driver_holds_the_style(vowel_song):
    path, _ = vowel_song
    t = {e: drive_audio(path, style=e, arc=False, quiet=True) for e in ("neutral", "happy", "sad", "powerful")}
    smile = {e: tr.channel("mouthSmileLeft").mean() for e, tr in t.items()}
    inner = {e: tr.channel("browInnerUp").mean() for e, tr in t.items()}
    assert smile["happy"] > smile["neutral"] + 0.15
    assert inner["sad"] > inner["neutral"] + 0.15
    assert t["powerful"].channel("jawOpen").max() > t["neutral"].channel("jawOpen").max()
    assert t["powerful"].channel("browDownLeft").mean() > 0.1
    with pytest.raises(ConfigError, match="style 'angry' is not known; choose one of neutral, happy"):
        drive_audio(path, style="angry")
    assert t["happy"].metadata["style_mix"] == {
        "neutral": 0.0,
        "happy": 1.0,
        "sad": 0.0,
        "tender": 0.0,
        "powerful": 0.0,
    }
    assert t["happy"].metadata["emotion_arc"] == []


def test_style_biases_the_arc(vowel_song):
    """With the arc on, --style moves the style mix toward its own point, not onto it."""
    path, _ = vowel_song
    t = {e: drive_audio(path, style=e, quiet=True) for e in ("neutral", "happy", "sad")}
    mix = {e: tr.metadata["style_mix"] for e, tr in t.items()}
    assert mix["happy"]["happy"] > mix["neutral"]["happy"] + 0.05
    assert mix["sad"]["sad"] > mix["neutral"]["sad"] + 0.05
    assert 0.0 < mix["happy"]["happy"] < 1.0  # a bias, not a replacement
    smile = {e: tr.channel("mouthSmileLeft").mean() for e, tr in t.items()}
    inner = {e: tr.channel("browInnerUp").mean() for e, tr in t.items()}
    assert smile["happy"] > smile["neutral"] + 0.03
    assert inner["sad"] > inner["neutral"] + 0.03


def test_cli_drive_writes_a_track(vowel_song, tmp_path):
    path, _ = vowel_song
    out = tmp_path / "t.csv"
    assert cli_main(["drive", str(path), "-o", str(out), "--fps", "25", "--seed", "1", "-q"]) == 0
    track = read_blendshape_csv(out)
    assert track.fps == pytest.approx(25.0)
    assert track.n_frames == round(sf.info(str(path)).duration * 25)
    direct = drive_audio(path, fps=25, seed=1, quiet=True)
    np.testing.assert_allclose(track.weights, direct.weights, atol=1e-6)


def test_cli_drive_style_and_its_deprecated_emotion_alias(vowel_song, tmp_path, capsys):
    path, _ = vowel_song
    happy = drive_audio(path, style="happy", quiet=True)
    assert cli_main(["drive", str(path), "-o", str(tmp_path / "s.csv"), "--style", "happy", "-q"]) == 0
    assert capsys.readouterr().err == ""
    assert cli_main(["drive", str(path), "-o", str(tmp_path / "e.csv"), "--emotion", "happy", "-q"]) == 0
    assert capsys.readouterr().err.strip() == "singingbot drive: note: --emotion is deprecated; use --style"
    for name in ("s.csv", "e.csv"):
        np.testing.assert_allclose(read_blendshape_csv(tmp_path / name).weights, happy.weights, atol=1e-6)
    assert cli_main(["drive", str(path), "-o", str(tmp_path / "x.csv"), "--style", "angry", "-q"]) == 2
    assert capsys.readouterr().err.strip() == (
        "singingbot drive: error: style 'angry' is not known; choose one of neutral, happy, sad, tender, powerful"
    )


# --- input handling -----------------------------------------------------------------------------------------


def test_silent_audio_is_rest_face(tmp_path):
    path = write(tmp_path / "silence.wav", np.zeros(SR * 2, np.float32))
    track = drive_audio(path, quiet=True)
    assert track.n_frames == 60 and track.metadata["silent"] is True
    assert np.all(track.weights == 0) and np.all(track.head_pose == 0)


def test_stereo_and_sample_rates(tmp_path, vowel_song):
    from scipy.signal import resample_poly

    path, _ = vowel_song
    x, _ = sf.read(str(path), dtype="float32")
    ref = drive_audio(path, quiet=True)
    stereo = tmp_path / "stereo.wav"
    sf.write(str(stereo), np.stack([x, x], axis=1), SR, subtype="PCM_16")
    np.testing.assert_allclose(drive_audio(stereo, quiet=True).weights, ref.weights, atol=1e-9)
    for sr, up, down in ((8000, 1, 2), (96000, 6, 1)):
        other = write(tmp_path / f"x{sr}.wav", resample_poly(x, up, down).astype(np.float32), sr)
        track = drive_audio(other, quiet=True)
        assert track.n_frames == ref.n_frames
        assert np.corrcoef(track.channel("jawOpen"), ref.channel("jawOpen"))[0, 1] > 0.95
        assert np.corrcoef(track.channel("mouthPucker"), ref.channel("mouthPucker"))[0, 1] > 0.9


def test_bad_audio_one_line_errors(tmp_path, capsys):
    empty = tmp_path / "empty.wav"
    empty.write_bytes(b"")
    with pytest.raises(AudioInputError, match=r"empty.wav: audio file is empty \(0 bytes\)"):
        drive_audio(empty)
    no_samples = write(tmp_path / "nosamples.wav", np.zeros(0, np.float32))
    with pytest.raises(AudioInputError, match="nosamples.wav: audio has no samples"):
        drive_audio(no_samples)
    corrupt = tmp_path / "corrupt.wav"
    corrupt.write_bytes(b"RIFF" + bytes(range(256)) * 8)
    assert cli_main(["drive", str(corrupt), "-o", str(tmp_path / "x.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert (
        err.startswith("singingbot drive: error: ")
        and "corrupt.wav: cannot read as audio: not a media file this reader understands" in err
    )
    assert len(err.splitlines()) == 1
    assert cli_main(["drive", str(tmp_path / "absent.wav"), "-o", str(tmp_path / "x.csv")]) == 2
    assert "absent.wav: audio file not found" in capsys.readouterr().err


HOUR_SCRIPT = r"""
import sys

import numpy as np
import soundfile as sf


def peak_rss_mb():
    # VmHWM belongs to this process image (ru_maxrss would include the parent's RSS at fork time)
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) // 1024


path, out = sys.argv[1], sys.argv[2]
sr = 8000
t = np.arange(sr * 60) / sr
minute = (0.3 * np.sin(2 * np.pi * 220 * t) * (np.sin(2 * np.pi * 0.5 * t) > 0)).astype(np.float32)
with sf.SoundFile(path, "w", sr, 1, "PCM_16") as f:
    for _ in range(60):
        f.write(minute)
from singingbot.sources import drive_audio
from singingbot.tracks import write_blendshape_csv
track = drive_audio(path, quiet=True)
write_blendshape_csv(track, out)
print(track.n_frames, peak_rss_mb())
"""


@pytest.mark.slow
def test_one_hour_file_is_streamed_with_bounded_memory(tmp_path):
    res = subprocess.run(
        [sys.executable, "-c", HOUR_SCRIPT, str(tmp_path / "hour.wav"), str(tmp_path / "hour.csv")],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert res.returncode == 0, res.stderr[-2000:]
    n_frames, max_rss_mb = (int(v) for v in res.stdout.split())
    assert n_frames == 3600 * 30
    # measured 359 MB (features, 100 Hz curves, the 108000 x 52 track and its CSV); decoding the whole
    # file with load_audio instead peaks at 764 MB
    assert max_rss_mb < 500, f"peak RSS {max_rss_mb} MB"


# --- lyrics -------------------------------------------------------------------------------------------------


@pytest.mark.skipif(shutil.which("text2wave") is None, reason="Festival text2wave is not installed")
def test_lyrics_alignment_on_festival_singing(tmp_path):
    pytest.importorskip("pocketsphinx", reason="pip install pocketsphinx==5.1.1 for --lyrics")
    song = tmp_path / "song.xml"
    notes = [("ah", "C4"), ("me", "E4"), ("be", "G4"), ("who", "E4")]
    body = "".join(f'<DURATION BEATS="1.2"><PITCH NOTE="{n}">{w}</PITCH></DURATION>' for w, n in notes)
    song.write_text(
        '<?xml version="1.0"?><!DOCTYPE SINGING PUBLIC "-//SINGING//DTD SINGING mark up//EN" "Singing.v0_1.dtd" []>'
        f'<SINGING BPM="60">{body}</SINGING>'
    )
    wav = tmp_path / "song.wav"
    subprocess.run(["text2wave", "-mode", "singing", str(song), "-o", str(wav)], check=True, capture_output=True)
    lyrics = tmp_path / "lyrics.txt"
    lyrics.write_text("ah me be who xqzzy")
    from singingbot.sources.lyrics_alignment import align_lyrics

    phones, unknown = align_lyrics(wav, "ah me be who xqzzy")
    assert unknown == ["xqzzy"]
    assert [p.phone for p in phones if p.phone in ("M", "B")] == ["M", "B"]
    track = drive_audio(wav, lyrics=str(lyrics), quiet=True)
    assert track.metadata["lyrics_alignment"] == "ok" and track.metadata["lyrics_unknown_words"] == ["xqzzy"]
    press = track.channel("mouthPressLeft")
    for p in phones:
        if p.phone in ("M", "B"):
            a, b = int(p.start * 30), int(np.ceil(p.end * 30)) + 1
            assert press[a:b].max() > 0.4, p
    with pytest.raises(ConfigError, match="none of the 2 word"):
        drive_audio(wav, lyrics="xqzzy qqqxz", quiet=True)


FESTIVAL_SONG = """<?xml version="1.0"?>
<!DOCTYPE SINGING PUBLIC "-//SINGING//DTD SINGING mark up//EN" "Singing.v0_1.dtd" []>
<SINGING BPM="60">
<DURATION BEATS="1.5"><PITCH NOTE="C5">ah</PITCH></DURATION><REST BEATS="0.5"></REST>
<DURATION BEATS="1.5"><PITCH NOTE="E5">he</PITCH></DURATION><REST BEATS="0.5"></REST>
<DURATION BEATS="1.5"><PITCH NOTE="G5">who</PITCH></DURATION><REST BEATS="0.5"></REST>
</SINGING>
"""


@pytest.mark.skipif(shutil.which("text2wave") is None, reason="Festival text2wave is not installed")
def test_festival_sung_melody_vowels(tmp_path):
    """Festival (kal voice) sings ah / he / who at 262 / 330 / 392 Hz; channel means per vowel differ."""
    xml = tmp_path / "song.xml"
    xml.write_text(FESTIVAL_SONG)
    wav = tmp_path / "song.wav"
    subprocess.run(["text2wave", "-mode", "singing", str(xml), "-o", str(wav)], check=True, capture_output=True)
    track = drive_audio(wav, quiet=True)
    feat = analyze([sf.read(str(wav), dtype="float32")[0]])
    on = feat.level_db > feat.level_db.max() - 25
    edges = np.flatnonzero(np.diff(np.r_[0, on.astype(int), 0]))
    spans = [(a / 100 + 0.15, b / 100 - 0.1) for a, b in zip(edges[::2], edges[1::2], strict=True) if b - a > 50]
    assert len(spans) == 3
    names = ["jawOpen", "mouthFunnel", "mouthPucker", "mouthStretchLeft", "mouthSmileLeft"]
    m = dict(zip("aiu", (means(track, s, names) for s in spans), strict=True))
    for v, row in m.items():
        print(v, {k: round(x, 2) for k, x in row.items()})
    assert m["a"]["jawOpen"] > max(m["i"]["jawOpen"], m["u"]["jawOpen"]) + 0.25
    assert m["i"]["mouthStretchLeft"] > max(m["a"]["mouthStretchLeft"], m["u"]["mouthStretchLeft"]) + 0.2
    assert m["u"]["mouthPucker"] > max(m["a"]["mouthPucker"], m["i"]["mouthPucker"]) + 0.2


def test_accompaniment_bleed_does_not_move_the_mouth(tmp_path, vowel_song):
    """A sustained chord 20 dB below the voice (playing through the pauses too) changes little."""
    path, spans = vowel_song
    x, _ = sf.read(str(path), dtype="float32")
    t = np.arange(len(x)) / SR
    chord = sum(np.sin(2 * np.pi * f * t) for f in (110.0, 138.6, 164.8, 220.0)).astype(np.float32)
    chord *= 0.1 * np.sqrt(np.mean(x[x != 0] ** 2)) / np.sqrt(np.mean(chord**2))
    mixed = write(tmp_path / "mixed.wav", x + chord)
    clean, noisy = drive_audio(path, quiet=True), drive_audio(mixed, quiet=True)
    assert np.corrcoef(clean.channel("jawOpen"), noisy.channel("jawOpen"))[0, 1] > 0.9
    pause = slice(0, int(0.25 * 30))  # chord only
    assert noisy.channel("jawOpen")[pause].max() < 0.15
    u = means(noisy, spans["u2"], ["mouthPucker"])["mouthPucker"]
    a = means(noisy, spans["a0"], ["mouthPucker"])["mouthPucker"]
    assert u > a + 0.3


def test_lyrics_refused_for_very_long_files(tmp_path):
    long = write(tmp_path / "long.wav", np.zeros(1000 * 60 * 21, np.float32), sr=1000)  # 21 min, tiny file
    with pytest.raises(
        ConfigError, match=r"long.wav: --lyrics alignment handles up to 20 min of audio, this file is 21.0"
    ):
        drive_audio(long, lyrics="la la la")


def test_blinks_prefer_pauses():
    from singingbot.sources.audio_driver.features import FRAME_RATE

    # 600 s of singing with a 0.5 s breath every 4 s: pauses are 12.5 % of the time
    t = np.arange(int(600 * FRAME_RATE)) / FRAME_RATE
    act = np.where((t % 4.0) < 3.5, 0.9, 0.0)
    times = blink_times(600.0, act, np.random.default_rng(0))
    in_pause = np.mean((times % 4.0) >= 3.5)
    # chance: 12.5 %; candidates within 0.6 s of a pause (42 % of them) move there with p = 0.7 -> ~30 %
    assert in_pause > 0.25, in_pause


def test_head_motion_follows_phrasing():
    from singingbot.sources.audio_driver.head_motion import sway_head

    fps = 30.0
    t = np.arange(int(60 * fps)) / fps
    act = np.where((t % 6.0) < 3.0, 0.9, 0.0)  # 3 s phrases, 3 s rests
    pose = sway_head(act, np.zeros_like(act), fps, np.random.default_rng(0))
    assert np.abs(pose).max() <= 0.15
    assert np.corrcoef(pose[:, 0], act)[0, 1] > 0.8  # nods down while singing
    singing, resting = (t % 6.0) < 3.0, (t % 6.0) >= 3.0
    assert pose[singing, 0].mean() > pose[resting, 0].mean() + 0.03
    still = sway_head(np.zeros_like(act), np.zeros_like(act), fps, np.random.default_rng(0))
    assert np.std(still[:, 1]) < 0.5 * np.std(pose[:, 1])  # a silent singer sways less


@pytest.mark.parametrize("style", ["neutral", "happy", "sad", "tender", "powerful"])
def test_every_style_gives_a_valid_track(style, vowel_song):
    path, _ = vowel_song
    track = drive_audio(path, style=style, quiet=True)
    assert track.weights.min() >= 0.0 and track.weights.max() <= 1.0
    assert track.metadata["style"] == style


def test_vibrato_moves_brows_not_jaw(tmp_path):
    def sustained(vib):
        x = np.concatenate(
            [np.zeros(4000, np.float32), synth_vowel("a", 262, 3.0, vibrato_cents=vib), np.zeros(4000, np.float32)]
        )
        track = drive_audio(write(tmp_path / f"v{vib}.wav", x), fps=100, arc=False, quiet=True)  # prosody alone
        return track.channel("jawOpen")[80:250], track.channel("browInnerUp")[80:250]

    jaw0, brow0 = sustained(0)
    jaw1, brow1 = sustained(100)
    assert np.ptp(jaw0) < 0.01 and np.ptp(jaw1) < 0.05  # measured 0.001 and 0.034
    assert abs(jaw1.mean() - jaw0.mean()) < 0.06
    assert brow0.mean() < 0.02 and brow1.mean() > 0.15  # measured 0.0 and 0.23


def test_dc_offset_is_not_sound(tmp_path, vowel_song):
    dc = write(tmp_path / "dc.wav", np.full(SR, 0.5, np.float32))
    assert drive_audio(dc, quiet=True).metadata["silent"] is True
    path, _ = vowel_song
    x, _ = sf.read(str(path), dtype="float32")
    scaled = write(tmp_path / "scaled.wav", x * 0.8)  # same level: the arc's loudness cue is absolute (dBFS)
    shifted = write(tmp_path / "shifted.wav", x * 0.8 + 0.15)
    ref, got = drive_audio(scaled, quiet=True), drive_audio(shifted, quiet=True)
    np.testing.assert_allclose(got.channel("jawOpen"), ref.channel("jawOpen"), atol=0.03)
