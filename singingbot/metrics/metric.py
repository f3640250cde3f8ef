"""What every metric of ``singingbot eval`` is: one class per file behind this small interface.

A metric is opened once per video (:meth:`Metric.open`, which may answer :class:`Unavailable` instead:
no weights, no driving track), sees every frame it asked for (:meth:`Metric.on_frame`, with the
extractor's :class:`~singingbot.sources.face_extractor.FaceObservation` or None when no face was found),
and gives its result at the end (:meth:`Metric.finish`) -- a value, or :class:`Unavailable` with the reason.
How the result goes into the JSON file, the terminal report and the benchmark tables is also the metric's
(:meth:`Metric.to_json`, :meth:`Metric.report_rows`, :meth:`Metric.columns`), so a new metric is one new
file. Defining a subclass with a ``name`` registers it (:mod:`singingbot.metrics.registry` lists them).
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

if TYPE_CHECKING:
    from singingbot.tracks import BlendshapeTrack

_CLASSES: dict[str, type[Metric]] = {}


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
        Named options of ``evaluate`` (``syncnet_weights``, ``emotion_model``, ``plot``); None when not given.
    """

    video: Path
    fps: float
    track: BlendshapeTrack | None = None
    options: Mapping[str, Any] = field(default_factory=dict)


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
        Registry key and JSON key (``"edr"``).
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
    """

    name: ClassVar[str]
    label: ClassVar[str] = ""
    frame_rate: ClassVar[float | None] = None
    higher_is_better: ClassVar[bool | None] = None
    decimals: ClassVar[int] = 3
    json_when_unavailable: ClassVar[dict[str, Any] | None] = None
    reason_key: ClassVar[str] = ""

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        name = cls.__dict__.get("name")
        if isinstance(name, str):
            _CLASSES[name] = cls

    def __init__(self, inputs: EvalInputs) -> None:
        self.inputs = inputs

    @classmethod
    def open(cls, inputs: EvalInputs) -> Metric | Unavailable:
        """A metric ready for this video's frames, or why it cannot be computed (default: always ready)."""
        return cls(inputs)

    @abc.abstractmethod
    def on_frame(self, t: float, rgb: np.ndarray, observation: Any) -> None:
        """One frame: ``t`` seconds after the first frame, ``rgb`` (H, W, 3) uint8 upright, the face or None."""

    @abc.abstractmethod
    def finish(self, audio: np.ndarray) -> Any:
        """The result, or :class:`Unavailable`; ``audio`` is the song, mono float32 at 16 kHz."""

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


def defined_metrics() -> dict[str, type[Metric]]:
    """Every Metric subclass defined so far with a ``name``, in definition order."""
    return dict(_CLASSES)


def forget_metric(name: str) -> None:
    """Unregister a metric (tests that define their own)."""
    _CLASSES.pop(name, None)
