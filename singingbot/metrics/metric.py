"""What every metric of ``singingbot eval`` is: one class per file behind this small interface.

A metric is opened once per video (:meth:`Metric.open`, which may answer :class:`Unavailable` instead:
no weights, no driving track), sees every frame it asked for (:meth:`Metric.on_frame`, with the
extractor's :class:`~singingbot.sources.face_extractor.FaceObservation` or None when no face was found),
and gives its result at the end (:meth:`Metric.finish`) -- a value, or :class:`Unavailable` with the reason.
How the result goes into the JSON file, the terminal report and the benchmark tables is also the metric's
(:meth:`Metric.to_json`, :meth:`Metric.report_rows`, :meth:`Metric.columns`), and so are the options it
reads (:attr:`Metric.options`, :class:`MetricOption`: ``evaluate`` keywords and ``singingbot eval`` flags), so a
new metric is one new file in :mod:`singingbot.metrics.plugins` providing ``PLUGIN = <its class>``
(:mod:`singingbot.metrics.registry` finds it).
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Literal

import numpy as np

if TYPE_CHECKING:
    from singingbot.metrics.song_audio import SongAudio
    from singingbot.tracks import BlendshapeTrack


@dataclass(frozen=True)
class Unavailable:
    """A metric without a value, and why (``"no driving track given (--track)"``)."""

    reason: str


@dataclass(frozen=True)
class EvalInputs:
    """What a metric may use besides the frames.

    Attributes
    ----------
    video : Path
    fps : float
        The video's frame rate.
    track : BlendshapeTrack or None
        The track that drove the robot (``--track``).
    options : mapping
        Every registered metric's :class:`MetricOption` by name (``evaluate`` keywords); None when not given.
    """

    video: Path
    fps: float
    track: BlendshapeTrack | None = None
    options: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class MetricOption:
    """One option a metric reads: a keyword of ``evaluate`` and a flag of ``singingbot eval``.

    Attributes
    ----------
    name : str
        ``evaluate`` keyword and key of :attr:`EvalInputs.options` (``"syncnet_weights"``); the CLI flag is
        ``--`` + the name with ``-`` for ``_`` (``--syncnet-weights``).
    help : str or callable
        The flag's help (a callable is called when the parser is built, e.g. to list a registry).
    type : callable
        Text -> value for the CLI (default :class:`~pathlib.Path`).
    env : str or None
        The environment variable the metric reads when the option is not given.
    file : {"", "input", "output"}
        The option names a file the run reads (``"input"``: never overwritten) or writes (``"output"``: checked
        before any work, written atomically).
    suffixes : tuple of str
        Accepted suffixes of an output file (lower case, empty: any).
    choices : callable or None
        () -> the accepted values (read when the parser is built).
    """

    name: str
    help: str | Callable[[], str]
    type: Callable[[str], Any] = Path
    env: str | None = None
    file: Literal["", "input", "output"] = ""
    suffixes: tuple[str, ...] = ()
    choices: Callable[[], Sequence[str]] | None = None

    @property
    def flag(self) -> str:
        """The CLI flag, ``--syncnet-weights`` for ``syncnet_weights``."""
        return "--" + self.name.replace("_", "-")

    def help_text(self) -> str:
        """:attr:`help`, called if it is a callable."""
        return self.help() if callable(self.help) else self.help


@dataclass(frozen=True)
class Column:
    """One column of the benchmark tables, read from an eval JSON dict.

    Attributes
    ----------
    key : str
        Column id (``"edr"``, ``"sync_r0"``).
    label : str
        Column header.
    value : callable
        eval JSON dict -> float or None.
    reason : callable
        eval JSON dict -> why the value is None ("" when unknown).
    higher_is_better : bool or None
        Direction for the ordering check; None: not ranked (e.g. an offset).
    decimals : int
        Digits printed.
    sync : bool
        A lip-sync column (the paper's claim "RT is worst on sync" is checked on these).
    claim_best : bool
        The paper claims "Ours" is best on it.
    in_paper : bool
        The paper reports it (the tables put a "(paper)" column next to it).
    """

    key: str
    label: str
    value: Callable[[dict], Any]
    reason: Callable[[dict], str]
    higher_is_better: bool | None
    decimals: int
    sync: bool = False
    claim_best: bool = False
    in_paper: bool = False


def json_path(*keys: str) -> Callable[[dict], Any]:
    """A reader of ``d[k1][k2]...`` that answers None where a level is missing."""

    def read(d: dict) -> Any:
        for k in keys:
            if not isinstance(d, dict):
                return None
            d = d.get(k)
        return d

    return read


def json_reason(key: str) -> Callable[[dict], str]:
    """A reader of the reason string at ``d[key]`` ("" when absent)."""
    return lambda d: str(d.get(key) or "")


class Metric(abc.ABC):
    """One metric of a robot video.

    Class attributes
    ----------------
    name : str
        Registry name (the plug-in file's name) and JSON key (``"edr"``).
    label : str
        Row name in the terminal report (default: ``name``).
    frame_rate : float or None
        None: :meth:`on_frame` sees every decoded frame; a rate: frames converted to it first
        (``ffmpeg -r`` rule, :mod:`~singingbot.metrics.fps_resample`), as the lip-sync scores need 25 fps.
    higher_is_better, decimals : bool or None, int
        For the default :meth:`columns` and :meth:`result_rows`.
    json_when_unavailable : dict, optional
        The value keys of :meth:`result_json` as written without a result (default ``{name: None}``).
    reason_key : str
        Key of the reason in eval's JSON (default ``<name>_reason``).
    options : tuple of MetricOption
        The options this metric reads from :attr:`EvalInputs.options`.
    """

    name: ClassVar[str]
    label: ClassVar[str] = ""
    frame_rate: ClassVar[float | None] = None
    higher_is_better: ClassVar[bool | None] = None
    decimals: ClassVar[int] = 3
    json_when_unavailable: ClassVar[dict[str, Any] | None] = None
    reason_key: ClassVar[str] = ""
    options: ClassVar[tuple[MetricOption, ...]] = ()

    def __init__(self, inputs: EvalInputs) -> None:
        self.inputs = inputs

    @classmethod
    def check_options(cls, options: Mapping[str, Any]) -> None:
        """Refuse bad option values before any work (raise :class:`~singingbot.errors.ConfigError`; default: none)."""
        return None

    @classmethod
    def open(cls, inputs: EvalInputs) -> Metric | Unavailable:
        """A metric ready for this video's frames, or why it cannot be computed (default: always ready)."""
        return cls(inputs)

    @abc.abstractmethod
    def on_frame(self, t: float, rgb: np.ndarray, observation: Any) -> None:
        """One frame: ``t`` seconds after the first frame, ``rgb`` (H, W, 3) uint8 upright, the face or None."""

    @abc.abstractmethod
    def finish(self, audio: SongAudio | np.ndarray) -> Any:
        """The result, or :class:`Unavailable`.

        ``audio`` is what the metrics read of the song (:class:`~singingbot.metrics.song_audio.SongAudio`:
        ``evaluate`` streams it, never holding the whole song; its ``samples()`` decodes the whole song for a
        metric that needs it), or the song itself, mono float32 at 16 kHz, from a caller that holds it.
        """

    @classmethod
    def result_json(cls, result: Any) -> dict[str, Any]:
        """The value keys a result adds to eval's JSON (default ``{name: result}``)."""
        return {cls.name: result}

    @classmethod
    def result_rows(cls, result: Any) -> list[tuple[str, str]]:
        """``(row name, text)`` rows of the terminal report for a result (default: the number)."""
        return [(cls.label or cls.name, f"{result:.{cls.decimals}f}")]

    @classmethod
    def to_json(cls, outcome: Any) -> dict[str, Any]:
        """The keys this metric adds to eval's JSON: :meth:`result_json` (or :attr:`json_when_unavailable`), then
        the reason (None with a result)."""
        reason_key = cls.reason_key or f"{cls.name}_reason"
        if isinstance(outcome, Unavailable):
            empty = {cls.name: None} if cls.json_when_unavailable is None else cls.json_when_unavailable
            return {**empty, reason_key: outcome.reason}
        return {**cls.result_json(outcome), reason_key: None}

    @classmethod
    def report_rows(cls, outcome: Any) -> list[tuple[str, str]]:
        """``(row name, text)`` rows of the terminal report; one ``unavailable: <reason>`` row without a result."""
        if isinstance(outcome, Unavailable):
            return [(cls.label or cls.name, f"unavailable: {outcome.reason}")]
        return cls.result_rows(outcome)

    @classmethod
    def columns(cls) -> tuple[Column, ...]:
        """The benchmark-table columns read from :meth:`to_json`'s keys."""
        return (
            Column(
                cls.name,
                cls.label or cls.name,
                json_path(cls.name),
                json_reason(cls.reason_key or f"{cls.name}_reason"),
                cls.higher_is_better,
                cls.decimals,
            ),
        )
