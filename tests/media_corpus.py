"""A damaged-media corpus, made on the fly (nothing committed): small clips and what is done to them.

:func:`make_corpus` writes every case into a folder and returns ``{case: path}``. The base clip is the
astronaut photo (scikit-image, public domain) moving slightly, H.264 in mp4 with AAC mono audio (a 220 Hz tone); damage is byte surgery on the packets PyAV reports (``packet.pos``,
``packet.size``), so each case is exactly the damage its name says.
"""

from __future__ import annotations

import os
from fractions import Fraction
from pathlib import Path

import av
import numpy as np
import soundfile as sf

FPS = 25
SECONDS = 2.0
SR = 16000
SIZE = 192


def _frames(n: int, width: int = SIZE, height: int = SIZE) -> list[np.ndarray]:
    from skimage import data
    from skimage.transform import resize

    img = data.astronaut()[:300, 80:380]  # the face fills the frame
    out = []
    for k in range(n):
        dx = int(round(6 * np.sin(2 * np.pi * k / n)))
        crop = np.roll(img, dx, axis=1)
        out.append((resize(crop, (height, width), anti_aliasing=True) * 255).astype(np.uint8))
    return out


def tone(seconds: float = SECONDS, sr: int = SR, channels: int = 1) -> np.ndarray:
    """(n, channels) float32: 220 Hz at 0.3 with a 40 ms rise and fall."""
    t = np.arange(int(seconds * sr)) / sr
    x = 0.3 * np.sin(2 * np.pi * 220 * t) * np.clip(np.minimum(t, t[-1] - t) / 0.04, 0, 1)
    return np.repeat(x[:, None], channels, axis=1).astype(np.float32)


def write_clip(
    path: Path,
    *,
    video: bool = True,
    audio: bool = True,
    width: int = SIZE,
    height: int = SIZE,
    vcodec: str = "libx264",
    acodec: str = "aac",
    vfr: bool = False,
    pts_jump_at: int | None = None,
    pts_back_at: int | None = None,
) -> Path:
    """A base clip (see the module docstring) with the layout options given."""
    n = int(SECONDS * FPS)
    with av.open(str(path), "w") as out:
        vs = None
        if video:
            ms_clock = bool(vfr or pts_jump_at or pts_back_at)  # timestamps in ms, so they can be irregular
            vs = out.add_stream(vcodec, rate=1000 if ms_clock else FPS)
            vs.width, vs.height, vs.pix_fmt = width, height, "yuv420p"
            if vcodec == "libx264":
                vs.options = {"preset": "ultrafast", "g": "10", "bf": "0"}
        as_ = None
        if audio:
            as_ = out.add_stream(acodec, rate=SR if acodec != "ac3" else 48000)
            as_.layout = "mono"
        if vs is not None:
            t_ms = 0.0
            for k, rgb in enumerate(_frames(n, width, height)):
                frame = av.VideoFrame.from_ndarray(rgb, format="rgb24")
                if not ms_clock:
                    frame.pts, frame.time_base = k, Fraction(1, FPS)
                else:
                    frame.pts = int(round(t_ms))
                    step = 1000 / FPS * (0.5 if vfr and k % 2 else 1.5 if vfr else 1.0)
                    t_ms += step
                    if pts_jump_at is not None and k == pts_jump_at:
                        t_ms += 500
                    frame.time_base = Fraction(1, 1000)
                for p in vs.encode(frame):
                    out.mux(_step_back(p, pts_back_at))
            for p in vs.encode(None):
                out.mux(_step_back(p, pts_back_at))
        if as_ is not None:
            sr = as_.rate
            x = tone(SECONDS, sr)[:, 0]
            chunk = 1024 if acodec == "aac" else 1536
            for start in range(0, len(x), chunk):
                frame = av.AudioFrame.from_ndarray(x[None, start : start + chunk].copy(), format="fltp", layout="mono")
                frame.sample_rate, frame.pts, frame.time_base = sr, start, Fraction(1, sr)
                for p in as_.encode(frame):
                    out.mux(p)
            for p in as_.encode(None):
                out.mux(p)
    return path


BACK_MS = 300
"""How far the timestamps step back at ``pts_back_at``."""


def _step_back(packet: av.Packet, back_at: int | None) -> av.Packet:
    """Frames from ``back_at + 1`` on stamped ``BACK_MS`` earlier (ms clock): the timestamps go backwards once.

    A muxer refuses decoding times that go backwards, so the decoding time becomes the frame index (ms, always
    increasing and below the stamps); Matroska stores only the stamp, which is what readers see.
    """
    if back_at is None or packet.pts is None:
        return packet
    index = int(round(packet.pts * FPS / 1000))
    if index > back_at:
        packet.pts -= BACK_MS
    packet.dts = index
    return packet


def packets(path: Path, kind: str) -> list[tuple[int, int, float]]:
    """``(file offset, size, time s)`` of every packet of the first ``kind`` ("audio"/"video") stream."""
    with av.open(str(path)) as c:
        stream = c.streams.audio[0] if kind == "audio" else c.streams.video[0]
        return [
            (p.pos, p.size, float(p.pts * p.time_base))
            for p in c.demux(stream)
            if p.size and p.pos is not None and p.pos >= 0
        ]


def corrupt(path: Path, kind: str, which: str, *, out: Path) -> tuple[Path, float]:
    """Copy ``path`` to ``out`` with one ``kind`` packet (``first``, ``mid``, ``last``) overwritten; returns its time."""
    data = bytearray(path.read_bytes())
    pk = packets(path, kind)
    index = {"first": 0, "mid": len(pk) // 2, "last": len(pk) - 1}[which]
    pos, size, t = pk[index]
    rng = np.random.default_rng(index)
    data[pos : pos + size] = rng.integers(0, 256, size, dtype=np.uint8).tobytes()
    if kind == "video":  # an H.264 NAL header that no decoder accepts: forbidden bit set
        data[pos + 4] = 0xFF
    out.write_bytes(bytes(data))
    return out, t


def make_corpus(folder: Path) -> dict[str, Path]:
    """Every case of docs/bad-input.md's media table, written into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    c: dict[str, Path] = {}
    base = write_clip(folder / "clean.mp4")
    c["clean"] = base
    for kind in ("audio", "video"):
        for which in ("first", "mid", "last"):
            c[f"{kind}_packet_{which}"] = corrupt(base, kind, which, out=folder / f"{kind}_{which}.mp4")[0]
    raw = base.read_bytes()
    mid = packets(base, "video")[len(packets(base, "video")) // 2]
    cut = folder / "truncated.mp4"  # cut in the middle of a packet
    cut.write_bytes(raw[: mid[0] + mid[1] // 2])
    c["truncated_mid_packet"] = cut
    mkv = write_clip(folder / "clean.mkv")
    cutmkv = folder / "truncated.mkv"
    mkvp = packets(mkv, "video")
    cutmkv.write_bytes(mkv.read_bytes()[: mkvp[len(mkvp) // 2][0] + 7])
    c["truncated_mkv"] = cutmkv
    liar = folder / "duration_lies.mkv"
    liar.write_bytes(_lie_duration(mkv.read_bytes()))
    c["duration_header_lies"] = liar
    c["timestamps_jump"] = write_clip(folder / "jump.mkv", pts_jump_at=20)
    c["timestamps_backwards"] = write_clip(folder / "backwards.mkv", pts_back_at=20)
    c["vfr"] = write_clip(folder / "vfr.mkv", vfr=True)
    rotated = folder / "rotated.mp4"
    rotated.write_bytes(_rotate_90(base.read_bytes()))
    c["rotation_90"] = rotated
    c["odd_size_321x241"] = write_clip(folder / "odd.mkv", width=321, height=241, vcodec="mpeg4")
    c["no_audio_track"] = write_clip(folder / "silent_film.mp4", audio=False)
    c["no_video_track"] = write_clip(folder / "audio_only.m4a", video=False)
    c["mpeg4_ac3_avi"] = write_clip(folder / "clip.avi", vcodec="mpeg4", acodec="ac3")
    c["avi_audio_packet_mid"] = corrupt(c["mpeg4_ac3_avi"], "audio", "mid", out=folder / "clip_bad_audio.avi")[0]
    empty = folder / "empty.mp4"
    empty.write_bytes(b"")
    c["zero_bytes"] = empty
    text = folder / "notes.mp4"
    text.write_text("this is a text file, not a video\n")
    c["text_with_media_suffix"] = text
    x = tone()
    for subtype, name in (("PCM_U8", "wav_8bit"), ("PCM_24", "wav_24bit"), ("FLOAT", "wav_32float")):
        p = folder / f"{name}.wav"
        sf.write(p, x, SR, subtype=subtype)
        c[name] = p
    for sr in (8000, 96000):
        p = folder / f"wav_{sr // 1000}k.wav"
        sf.write(p, tone(SECONDS, sr), sr, subtype="PCM_16")
        c[f"wav_{sr // 1000}khz"] = p
    for ch, name in ((2, "stereo"), (6, "5.1")):
        p = folder / f"wav_{name}.wav"
        sf.write(p, tone(SECONDS, SR, ch), SR, subtype="PCM_16")
        c[f"wav_{name}"] = p
    for fmt, ext in (("FLAC", "flac"), ("OGG", "ogg"), ("MP3", "mp3")):
        p = folder / f"song.{ext}"
        sf.write(p, tone(SECONDS, 44100 if ext == "mp3" else SR), 44100 if ext == "mp3" else SR, format=fmt)
        c[ext] = p
    stereo = tone(SECONDS, SR, 2)
    stereo[:, 1] = -stereo[:, 0]
    p = folder / "stereo_cancelling.wav"
    sf.write(p, stereo, SR, subtype="PCM_16")
    c["stereo_cancelling"] = p
    for size_field, name in ((1000, "wav_size_small"), (0, "wav_size_zero")):
        p = folder / f"{name}.wav"
        sf.write(p, x, SR, subtype="PCM_16")
        p.write_bytes(_set_wav_data_size(p.read_bytes(), size_field))
        c[name] = p
    return c


def _rotate_90(raw: bytes) -> bytes:
    """An mp4 whose video track header (``tkhd``, the first track) carries a 90-degree display matrix."""
    import struct

    i = raw.index(b"tkhd") + 4
    offset = i + (52 if raw[i] == 1 else 40)
    matrix = struct.pack(">9i", 0, 0x10000, 0, -0x10000, 0, 0, 0, 0, 0x40000000)
    return raw[:offset] + matrix + raw[offset + 36 :]


def _set_wav_data_size(raw: bytes, size: int) -> bytes:
    i = raw.index(b"data")
    return raw[: i + 4] + size.to_bytes(4, "little") + raw[i + 8 :]


def _lie_duration(raw: bytes) -> bytes:
    """A Matroska file whose Segment Info Duration (element 0x4489, float) says 600 s."""
    import struct

    i = raw.index(b"\x44\x89")
    size = raw[i + 2] & 0x0F if raw[i + 2] & 0x80 else None
    if raw[i + 2] == 0x88:  # 8-byte float, in ms (TimecodeScale 1e6)
        return raw[: i + 3] + struct.pack(">d", 600000.0) + raw[i + 11 :]
    if raw[i + 2] == 0x84:
        return raw[: i + 3] + struct.pack(">f", 600000.0) + raw[i + 7 :]
    raise ValueError(f"unexpected Duration element size {size}")


if __name__ == "__main__":
    import sys

    for name, path in make_corpus(Path(sys.argv[1])).items():
        print(f"{name:24s} {os.path.getsize(path):8d} {path}")


def faceless_clip(path: Path, *, fps: float = 30.0, seconds: float = 3.5, size: int = 64, seed: int = 0) -> Path:
    """A video with no face in it: grey noise (values 100-139), ``size`` px square, seeded; returns ``path``."""
    from singingbot.io.video import Mp4Writer

    rng = np.random.default_rng(seed)
    with Mp4Writer(path, fps, size, size) as writer:
        for _ in range(int(seconds * fps)):
            writer.write(rng.integers(100, 140, (size, size, 3), dtype=np.uint8))
    return path
