"""Plain-text table of an :class:`~singingbot.metrics.evaluator.EvalResult` for the terminal."""

from singingbot.metrics.evaluator import EvalResult
from singingbot.metrics.registry import metric_classes


def format_report(res: EvalResult) -> str:
    """Multi-line summary: the video, then each registered metric's rows (unavailable ones with their reason)."""
    face = f"face in {res.n_frames_with_face}"
    rows: list[tuple[str, str]] = [
        ("video", f"{res.video} ({res.n_frames} frames, {res.fps:g} fps, {res.duration_s:.2f} s, {face})"),
    ]
    for name, cls in metric_classes().items():
        if name in res.results:
            rows += cls.report_rows(res.results[name])
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k.ljust(width)}  {v}" for k, v in rows)
