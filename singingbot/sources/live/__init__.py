"""Live frame sources for ``singingbot mirror``: frames arrive in real time, the newest wins.

- :class:`~singingbot.sources.live.stream.StreamSource`: a video file fed at its own frame rate (``--stream``).
- :class:`~singingbot.sources.live.camera.CameraSource`: an OpenCV ``VideoCapture`` device (``--camera``).
- :class:`~singingbot.sources.live.face.LiveFaceReader`: frame -> MediaPipe -> weights + relative head pose,
  with the lost-face rule (hold, then ease to rest).

A new source is one new file: a :class:`~singingbot.sources.live.frames.FrameSource` subclass whose
``_produce`` puts frames into the shared newest-wins slot.
"""
