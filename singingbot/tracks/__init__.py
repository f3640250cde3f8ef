"""Track types and their CSV formats."""

from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.tracks.csv_io import read_blendshape_csv, read_motor_csv, write_blendshape_csv, write_motor_csv
from singingbot.tracks.motor_track import MotorTrack

__all__ = [
    "BlendshapeTrack",
    "MotorTrack",
    "read_blendshape_csv",
    "read_motor_csv",
    "write_blendshape_csv",
    "write_motor_csv",
]
