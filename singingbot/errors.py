"""Typed exceptions. Every one of them is reported by the CLI as one line with exit code 2."""


class SingingBotError(Exception):
    """Base class: a user-facing problem with input, configuration or environment.

    Its message is always one line: line breaks that come from the input itself (e.g. a YAML key that holds a
    newline) are shown escaped as ``\\n``.
    """

    def __str__(self) -> str:
        return super().__str__().replace("\r", "\\r").replace("\n", "\\n")


class ConfigError(SingingBotError):
    """A YAML config is malformed or names something unknown (message names file and key)."""


class TrackFormatError(SingingBotError):
    """A track CSV has missing, extra or misspelt columns or unparsable cells."""


class InvalidTrackError(SingingBotError):
    """Track values are wrong: bad shape, NaN/inf, out of range, non-monotonic time."""


class AudioInputError(SingingBotError):
    """An audio file is missing, empty, corrupt or unusable."""


class VideoInputError(SingingBotError):
    """A video file is missing, empty, corrupt or unusable."""


class NoFaceError(SingingBotError):
    """No face was detected where one is required."""


class MissingResourceError(SingingBotError):
    """A model or file the user must supply is absent (message names file, source and option)."""


class RenderBackendError(SingingBotError):
    """No off-screen OpenGL backend (EGL or OSMesa) could be initialised."""


class SongInputError(SingingBotError):
    """A song specification (lyrics, melody, language, style) is malformed or unsupported."""


class RobotError(SingingBotError):
    """A robot cannot be made, reached or commanded: unknown backend, bad plug-in, unopenable or lost port."""


class AudioDeviceError(SingingBotError):
    """An audio output device does not exist or cannot play (PortAudio)."""


class FaceModelError(SingingBotError):
    """A face-model file or folder exists but is not a usable ICT Face Model."""
