"""A runs folder: ``<method>/<song>.mp4`` for every method (what ``benchmarks/table1.py`` writes in ``runs/``)."""

from dataclasses import dataclass
from pathlib import Path

from singingbot.errors import VideoInputError
from singingbot.io.video import video_info
from singingbot.study.errors import StudyInputError

# The four rows of the paper's Table II, as benchmarks/table1.py names its run folders.
TABLE2_METHODS: tuple[str, ...] = ("rt", "nnr", "zhu", "ours")


@dataclass(frozen=True)
class Runs:
    """The videos a study can cut its clips from.

    Attributes
    ----------
    folder : Path
    methods : tuple of str
        Method names (folder names), in the order asked.
    songs : tuple of str
        Song stems that every chosen method has, sorted.
    durations : dict
        Song stem -> the shortest of that song's videos over the methods, in seconds.
    fps : dict
        Song stem -> frame rate of its first method's video (excerpt starts are whole frames of it).
    """

    folder: Path
    methods: tuple[str, ...]
    songs: tuple[str, ...]
    durations: dict[str, float]
    fps: dict[str, float]

    def video(self, method: str, song: str) -> Path:
        """The run video of one method and song."""
        return self.folder / method / f"{song}.mp4"


def _method_folders(folder: Path) -> dict[str, set[str]]:
    """Method name -> song stems, for every sub-folder holding mp4 files (``_drivers`` and dot folders skipped)."""
    found = {}
    for sub in sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith(("_", "."))):
        stems = {p.stem for p in sub.glob("*.mp4") if not p.name.startswith(".")}
        if stems:
            found[sub.name] = stems
    return found


def find_study_runs(folder: str | Path, *, methods: tuple[str, ...] | None = None, clip_s: float) -> Runs:
    """Check a runs folder and list the songs every method has, with their usable length.

    Parameters
    ----------
    folder : path of ``<method>/<song>.mp4`` videos
    methods : tuple of str, optional
        Methods to use. Default: the paper's four (``rt, nnr, zhu, ours``) if the folder has any of them,
        else every method folder found.
    clip_s : float
        Excerpt length in seconds; every video of a used song must be at least this long.

    Raises
    ------
    StudyInputError
        Missing folder, a method asked for but absent, fewer than 2 methods, no song common to all
        methods, a video shorter than ``clip_s`` or without an audio track.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise StudyInputError(f"{folder}: runs folder not found")
    found = _method_folders(folder)
    if methods is None:
        methods = TABLE2_METHODS if any(m in found for m in TABLE2_METHODS) else tuple(found)
    missing = [m for m in methods if m not in found]
    if missing:
        have = ", ".join(found) or "none"
        raise StudyInputError(
            f"{folder}: has {len(methods) - len(missing)} of the {len(methods)} methods asked; no <method>/<song>.mp4 "
            f"videos for {', '.join(missing)} (method folders found: {have})"
        )
    if len(methods) < 2:
        raise StudyInputError(
            f"{folder}: a study compares at least 2 methods, found {len(methods)} ({', '.join(methods)})"
        )
    songs = sorted(set.intersection(*(found[m] for m in methods)))
    if not songs:
        raise StudyInputError(f"{folder}: no song has a video for every method ({', '.join(methods)})")
    durations, rates = {}, {}
    for song in songs:
        lengths = []
        for m in methods:
            path = folder / m / f"{song}.mp4"
            try:
                info = video_info(path)
            except VideoInputError as exc:
                raise StudyInputError(str(exc)) from None
            if not info.has_audio:
                raise StudyInputError(f"{path}: has no audio track; study clips need the song with the face")
            if info.duration + 1e-6 < clip_s:
                raise StudyInputError(
                    f"{path}: is {info.duration:.2f} s long, shorter than the {clip_s:g} s clips asked (--clip-s)"
                )
            lengths.append(info.duration)
        durations[song] = min(lengths)
        rates[song] = video_info(folder / methods[0] / f"{song}.mp4").fps
    return Runs(folder, tuple(methods), tuple(songs), durations, rates)
