"""A sim head reused through play_song (reset between songs) gives the videos of a new head per song."""

import numpy as np
import pytest
import soundfile as sf

from singingbot.gl_context import gl_context
from singingbot.sim.song_video import play_song, sim_robot
from singingbot.tracks import MotorTrack

FPS = 30.0


def _track(seed: int, n: int = 12) -> MotorTrack:
    rest = MotorTrack(np.zeros((1, 32)), FPS).layout.rest
    rng = np.random.default_rng(seed)
    values = np.clip(rest + np.cumsum(rng.normal(0.0, 0.05, size=(n, rest.size)), axis=0), 0.0, 1.0)
    return MotorTrack(values, FPS)


@pytest.fixture(scope="module")
def song(tmp_path_factory):
    path = tmp_path_factory.mktemp("song") / "tone.wav"
    t = np.arange(int(16000 * 0.4)) / 16000
    sf.write(path, 0.3 * np.sin(2 * np.pi * 220 * t), 16000)
    return path


def test_reused_head_plays_the_videos_of_new_heads(song, tmp_path):
    tracks = [_track(1), _track(2)]
    fresh = []
    for k, track in enumerate(tracks):
        play_song(song, track, tmp_path / f"fresh{k}.mp4", size=64, quiet=True)
        fresh.append((tmp_path / f"fresh{k}.mp4").read_bytes())
    with sim_robot(size=64, fps=FPS, layout=tracks[0].layout) as robot:
        for k, track in enumerate(tracks):
            other = gl_context(64, 64)  # e.g. the avatar's renderer between two songs: its context is current now
            other.free()
            result = play_song(song, track, tmp_path / f"reused{k}.mp4", size=64, quiet=True, robot=robot)
            assert result.n_frames == track.n_frames
            assert (tmp_path / f"reused{k}.mp4").read_bytes() == fresh[k]
        assert robot.is_connected  # left connected for the next song
        with pytest.raises(ValueError, match="not connected or not for this size, fps, seed and layout"):
            play_song(song, tracks[0], tmp_path / "other.mp4", size=128, quiet=True, robot=robot)
    assert fresh[0] != fresh[1]
