"""Plain-text table of an :class:`~singingbot.metrics.evaluator.EvalResult` for the terminal."""

from singingbot.metrics.evaluator import EvalResult


def _num(x: float | None, fmt: str = "{:.3f}") -> str:
    return "n/a" if x is None else fmt.format(x)


def format_report(res: EvalResult) -> str:
    """Multi-line summary: one metric per row, unavailable ones with their reason."""
    rows: list[tuple[str, str]] = [
        (
            "video",
            f"{res.video} ({res.n_frames} frames, {res.fps:g} fps, {res.duration_s:.2f} s, face in {res.n_frames_with_face})",
        ),
    ]
    if res.lse_d is not None:
        rows += [("LSE-D (lower better)", _num(res.lse_d)), ("LSE-C (higher better)", _num(res.lse_c))]
        rows += [("AV offset (frames @25fps)", str(res.av_offset))]
    else:
        rows += [("LSE-D / LSE-C", f"unavailable: {res.lse_reason}")]
    s = res.sync
    if s is not None and s.correlation is not None:
        rows += [
            (
                "envelope sync r (not LSE)",
                ("n/a" if s.correlation_at_zero is None else f"{s.correlation_at_zero:.3f}")
                + f" in sync (offset 0); best {s.correlation:.3f} at offset {s.offset:+d} "
                f"frames (peak - median {s.confidence:.3f})",
            )
        ]
    else:
        rows += [("envelope sync r (not LSE)", f"unavailable: {s.reason if s is not None else res.sync_reason}")]
    if res.edr is not None:
        top = ", ".join(f"{k} {v}" for k, v in list(res.edr_labels.items())[:3])
        note = "" if res.edr_paper_comparable else " (not comparable with the paper)"
        rows += [("EDR", f"{res.edr:.4f} [{res.edr_backend}]{note}; labels: {top}")]
    else:
        rows += [("EDR", f"unavailable: {res.edr_reason}")]
    if res.fidelity is not None:
        for name, c in res.fidelity.channels.items():
            rows.append(
                (f"fidelity {name}", f"r {c.r:.3f}, lag {c.lag:+d}" if c.r is not None else f"undefined: {c.reason}")
            )
        rows.append(("fidelity mean r", _num(res.fidelity.mean_r)))
    else:
        rows.append(("fidelity", f"unavailable: {res.fidelity_reason}"))
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k.ljust(width)}  {v}" for k, v in rows)
