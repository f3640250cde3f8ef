"""SingingBot: drive a robot face from a song (avatar -> blendshapes -> motors -> MuJoCo testbench)."""

__version__ = "0.1.0"
