"""What one kind of face source is: the option that picks it, and how it reads a song's face track.

A source kind is one file in ``singingbot/sources/kinds/`` providing ``PLUGIN = SourceKind(...)``
(the registry is :data:`singingbot.sources.selection.SOURCES`).
"""

import argparse
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from singingbot.tracks import BlendshapeTrack, MotorTrack


@dataclass(frozen=True)
class SourceRequest:
    """What a source kind reads from.

    Attributes
    ----------
    song : the song (any format :mod:`singingbot.io.audio` reads)
    path : the file given to the kind's option (None for the default kind)
    fps : frame rate of the face track wanted (frames per second)
    seed : seed of generated tracks (the audio-only driver)
    quiet : no progress bars or notes
    options : the kind's own options (``--timecode-fps`` of ``track``), by their argparse ``dest``
    """

    song: Path
    path: Path | None
    fps: float
    seed: int = 0
    quiet: bool = False
    options: dict[str, object] | None = None

    def option(self, name: str, default: object = None) -> object:
        """One of the kind's own options, ``default`` if it was not given to the command."""
        return (self.options or {}).get(name, default)


@dataclass(frozen=True)
class SourceKind:
    """One kind of face source.

    Attributes
    ----------
    flag : the option that picks it (``"--video"``); None for the default kind, used when no flag is given
    help : the option's help
    read : the face track of a request: a BlendshapeTrack (retargeted afterwards) or a MotorTrack (played as is)
    add_options : adds the kind's own options to a command's parser (they are passed in ``SourceRequest.options``)
    option_names : the argparse ``dest`` of those options
    """

    flag: str | None
    help: str
    read: Callable[[SourceRequest], BlendshapeTrack | MotorTrack]
    add_options: Callable[[argparse.ArgumentParser], None] | None = None
    option_names: tuple[str, ...] = ()

    @property
    def dest(self) -> str | None:
        """The argparse ``dest`` of :attr:`flag` (``"--video"`` -> ``"video"``)."""
        return self.flag.lstrip("-").replace("-", "_") if self.flag else None
