"""The MuJoCo Hobbs testbench: model generation, the SimHobbs robot interface, playback to video.

- :class:`SimHobbs`: LeRobot-style ``connect / send_action / get_observation / disconnect / settle``.
- :func:`play` (:mod:`singingbot.sim.playback`): a connected robot + MotorTrack + frame writer (+ recorder) ->
  frames, achieved positions, tracking report (:mod:`singingbot.sim.tracking`).
- :func:`play_song` (:mod:`singingbot.sim.song_video`): MotorTrack + song -> robot.mp4 (builds the sim and writer).
- ``python -m singingbot.sim play ...``: the command line (:mod:`singingbot.sim.cli`).
- :mod:`singingbot.sim.model`: generates ``singingbot/data/models/hobbs/`` (run ``python scripts/build_hobbs.py``).
"""

from singingbot.sim.hobbs import SimHobbs
from singingbot.sim.playback import PlayResult, play
from singingbot.sim.song_video import play_song

__all__ = ["PlayResult", "SimHobbs", "play", "play_song"]
