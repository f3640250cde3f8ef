"""Track reader plug-ins: one file per track file format (see :mod:`singingbot.tracks.track_reader`)."""
