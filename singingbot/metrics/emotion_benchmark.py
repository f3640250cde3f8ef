"""Scores of the known-answer emotion benchmark: one backend's readings of the ladder's rungs on one face.

Used by ``benchmarks/bench_emotion.py`` and its tests. Inputs are the per-frame MediaPipe readings of each
rung's video (:class:`RungReading`); outputs: EDR per rung, confusion of the held expressions (category
and valence-arousal quadrant), Spearman rho of the sweeps.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.stats import spearmanr

from singingbot.metrics.edr_math import emotion_dynamic_range
from singingbot.metrics.emfacs import EMOTIONS
from singingbot.metrics.emotion_ladder import Rung
from singingbot.metrics.emotion_recognition.recognizer import EmotionFrame
from singingbot.metrics.va_table import VA_COORDINATES

QUADRANTS: tuple[str, ...] = ("+V+A", "-V+A", "-V-A", "+V-A")


NEUTRAL_RADIUS = 0.1
"""A held expression whose mean point lies closer than this to the origin is read as neutral (no quadrant)."""


def quadrant(valence: float, arousal: float) -> str:
    """Valence-arousal quadrant name, or "neutral" within :data:`NEUTRAL_RADIUS` of the origin."""
    if np.hypot(valence, arousal) < NEUTRAL_RADIUS:
        return "neutral"
    v = "+V" if valence >= 0 else "-V"
    a = "+A" if arousal >= 0 else "-A"
    return v + a


TRUE_QUADRANT: dict[str, str] = {e: quadrant(*VA_COORDINATES[e]) for e in EMOTIONS}
QUADRANT_NAMES: tuple[str, ...] = (*QUADRANTS, "neutral")


@dataclass
class RungReading:
    """What one MediaPipe pass read on a rung's video.

    Attributes
    ----------
    weights : np.ndarray, shape (T, 52)
        ARKit weights per video frame (NaN rows: no face).
    found : np.ndarray of bool, shape (T,)
    pixel_frames : dict
        ``{backend name: [EmotionFrame or None per frame]}`` for backends that read pixels.
    pixel_seconds : dict
        Their total seconds.
    fps : float
    """

    weights: np.ndarray
    found: np.ndarray
    pixel_frames: dict[str, list[EmotionFrame | None]] = field(default_factory=dict)
    pixel_seconds: dict[str, float] = field(default_factory=dict)
    fps: float = 30.0


def backend_frames(reading: RungReading, backend: Any, name: str) -> tuple[list[EmotionFrame | None], float]:
    """Per-frame estimates of ``backend`` on a reading (None without a face) and the seconds it spent."""
    if not getattr(backend, "reads_blendshapes", False):
        return reading.pixel_frames[name], reading.pixel_seconds.get(name, 0.0)
    import time

    t0 = time.perf_counter()
    idx = np.flatnonzero(reading.found)
    clip = backend.predict_clip(reading.weights[idx], idx / reading.fps)
    out: list[EmotionFrame | None] = [None] * len(reading.found)
    for i, frame in zip(idx, clip, strict=True):
        out[i] = frame
    return out, time.perf_counter() - t0


def _va(frames: list[EmotionFrame | None]) -> np.ndarray:
    return np.array([(f.valence, f.arousal) if f is not None else (np.nan, np.nan) for f in frames])


def held_segments(labels: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """``(emotion, frame indices)`` of each held expression in a rung's labels, in order."""
    out, start = [], None
    for i in range(len(labels) + 1):
        cur = labels[i] if i < len(labels) else ""
        if start is not None and cur != labels[start]:
            out.append((str(labels[start]), np.arange(start, i)))
            start = None
        if start is None and cur in EMOTIONS:
            start = i
    return out


def score_face(ladder: dict[str, Rung], readings: dict[str, RungReading], backend: Any, name: str) -> dict:
    """Every number of one backend on one face: EDR per rung, held-expression confusion, sweep rho, cost."""
    result: dict[str, Any] = {"backend": getattr(backend, "name", name), "edr": {}, "faces_found": {}}
    seconds, frames_seen = 0.0, 0
    per_rung: dict[str, list[EmotionFrame | None]] = {}
    for rung_name, reading in readings.items():
        frames, spent = backend_frames(reading, backend, name)
        per_rung[rung_name] = frames
        seconds += spent
        frames_seen += int(reading.found.sum())
        va = _va(frames)
        ok = np.isfinite(va).all(axis=1)
        result["faces_found"][rung_name] = [int(ok.sum()), len(frames)]
        result["edr"][rung_name] = emotion_dynamic_range(va[ok]).area if ok.sum() >= 3 else None
    result["ms_per_frame"] = 1000.0 * seconds / max(frames_seen, 1)
    if "expressions" in per_rung:
        result.update(confusion(ladder["expressions"], per_rung["expressions"]))
    for sweep, axis in (("valence", 0), ("arousal", 1)):
        if sweep in per_rung:
            result[f"rho_{sweep}"] = sweep_rho(ladder[sweep], per_rung[sweep], axis)
    return result


def confusion(rung: Rung, frames: list[EmotionFrame | None]) -> dict:
    """Per held expression: frames per predicted category, the most frequent one, mean VA and its quadrant."""
    held = {}
    n = min(len(frames), len(rung.labels))
    for emotion, idx in held_segments(rung.labels[:n]):
        got = [frames[i] for i in idx if frames[i] is not None]
        counts: dict[str, int] = {}
        for f in got:
            counts[f.label] = counts.get(f.label, 0) + 1
        va = _va(got).mean(axis=0) if got else np.array([np.nan, np.nan])
        held[emotion] = {
            "counts": counts,
            "label": max(counts, key=counts.get) if counts else None,
            "va": va.tolist(),
            "quadrant": quadrant(*va) if got else None,
            "true_quadrant": TRUE_QUADRANT[emotion],
        }
    n_label = sum(h["label"] == e for e, h in held.items())
    n_quad = sum(h["quadrant"] == h["true_quadrant"] for h in held.values())
    return {"held": held, "held_label_correct": n_label, "held_quadrant_correct": n_quad}


def sweep_rho(rung: Rung, frames: list[EmotionFrame | None], axis: int) -> float | None:
    """Spearman rho of the estimated valence (axis 0) or arousal (1) against the sweep coordinate."""
    n = min(len(frames), len(rung.sweep))
    pairs = [(rung.sweep[i], (frames[i].valence, frames[i].arousal)[axis]) for i in range(n) if frames[i] is not None]
    if len(pairs) < 3:
        return None
    x, y = np.array(pairs).T
    if np.ptp(y) == 0:
        return 0.0
    return float(spearmanr(x, y).statistic)


# -- what the robot can form --------------------------------------------------------------------------------------
FORM_THRESHOLD = 0.1
"""An AU is formed on a face when its held reading exceeds the neutral gaps' by this much."""


def _shows_on_most(au: int, emotion: str, rises: list[dict[str, dict[int, float]]]) -> bool:
    """Whether ``au`` rises by :data:`FORM_THRESHOLD` for ``emotion`` on at least half of the faces."""
    shown = sum(rise.get(emotion, {}).get(au, 0.0) >= FORM_THRESHOLD for rise in rises)
    return bool(rises) and 2 * shown >= len(rises)


def au_rise(rung: Rung, reading: RungReading) -> dict[str, dict[int, float]]:
    """Per held expression, each AU's reading (held mean) minus the neutral frames' mean."""
    from singingbot.metrics.action_units import AU_INDEX, AU_NUMBERS, arkit_to_aus

    n = min(len(rung.labels), len(reading.weights))
    aus = arkit_to_aus(np.nan_to_num(reading.weights[:n]))
    ok = reading.found[:n]
    neutral = aus[(rung.labels[:n] == "neutral") & ok].mean(axis=0)
    out = {}
    for emotion, idx in held_segments(rung.labels[:n]):
        held = aus[idx[ok[idx]]].mean(axis=0) if ok[idx].any() else np.full(len(AU_INDEX), np.nan)
        out[emotion] = {au: float(held[i] - neutral[i]) for i, au in enumerate(AU_NUMBERS)}
    return out


def robot_formability(
    robot: dict[str, RungReading], ladder: dict[str, Rung], avatars: list[dict[str, RungReading]]
) -> dict:
    """Which expressions the robot forms, and why not: the ARKit shapes the mapping drops, the AUs that do not show.

    An expression is *formed* when at least half of the AUs that count for it (prototype, EMFACS variants; see
    :data:`~singingbot.metrics.emotion_recognition.backends.facs.SUPPORT`) and show for it on the avatars also
    show on the robot. An AU *shows* when MediaPipe's reading rises by :data:`FORM_THRESHOLD` over the neutral
    frames; on the avatars it must show on at least half of the identities in ``avatars`` (one identity's
    misreading does not change the reference). When none shows there, the prototype's readable AUs are the
    reference.
    """
    from singingbot.mapping import load_mapping_config
    from singingbot.metrics.action_units import AU_ALIASES, AU_SHAPES
    from singingbot.metrics.emfacs import PROTOTYPES
    from singingbot.metrics.emotion_recognition.backends.facs import EVIDENCE_AUS, SUPPORT

    config = load_mapping_config()
    dropped = set(config.excluded)
    rung = ladder["expressions"]
    on_robot = au_rise(rung, robot["expressions"])
    on_avatars = [au_rise(rung, avatar["expressions"]) for avatar in avatars]
    report, lines = {}, ["", "What the robot can form (expressions rung; AU rise = held minus neutral reading):"]
    for k, emotion in enumerate(PROTOTYPES):
        shapes = sorted({s for au in PROTOTYPES[emotion] for s in AU_SHAPES[AU_ALIASES.get(au, au)]})
        lost = [s for s in shapes if s in dropped]
        # the AUs that count for the emotion (prototype, EMFACS variants, appearance), among those MediaPipe reads
        relevant = [au for au, inside in zip(EVIDENCE_AUS, SUPPORT[k], strict=False) if inside] + [
            au for au in PROTOTYPES[emotion] if au not in EVIDENCE_AUS
        ]
        shows_avatar = [au for au in relevant if _shows_on_most(au, emotion, on_avatars)]
        shows_robot = [au for au in relevant if on_robot[emotion].get(au, 0.0) >= FORM_THRESHOLD]
        reference = shows_avatar or [au for au in PROTOTYPES[emotion] if au in EVIDENCE_AUS]
        missing = [au for au in reference if au not in shows_robot]
        formed = bool(shows_robot) and len(missing) <= len(reference) / 2
        report[emotion] = {
            "formed": formed,
            "shapes_dropped_by_mapping": lost,
            "aus_showing_on_avatar": shows_avatar,
            "aus_showing_on_robot": shows_robot,
            "aus_not_showing_on_robot": missing,
            "au_rise_robot": on_robot[emotion],
        }
        why = (
            f"mapping drops {', '.join(lost)}"
            if lost
            else "the mapping keeps every shape"
            + (f"; AUs {missing} do not show on the robot's face as MediaPipe reads it" if missing else "")
        )
        lines.append(
            f"  {emotion:9s} {'formed' if formed else 'NOT formed':10s} shows on avatar AUs {shows_avatar}, "
            f"on robot AUs {shows_robot}; {why}"
        )
    lines.append(f"  shapes the mapping drops: {', '.join(sorted(dropped)) or 'none'}")
    return {"expressions": report, "text": "\n".join(lines)}


# -- printing -----------------------------------------------------------------------------------------------------
def format_face_report(face: str, scored: dict) -> str:
    """One backend on one face: EDR per rung, the two confusion matrices, the sweeps' rho."""
    lines = [f"== {face} | backend {scored['backend']} ({scored['ms_per_frame']:.3f} ms/frame)"]
    edr = scored["edr"]
    lines.append("  EDR  " + "  ".join(f"{k} {'n/a' if v is None else f'{v:.4f}'}" for k, v in edr.items()))
    lost = {k: v for k, v in scored["faces_found"].items() if v[0] < v[1]}
    if lost:
        lines.append("  frames without a face: " + ", ".join(f"{k} {v[1] - v[0]} of {v[1]}" for k, v in lost.items()))
    if "held" in scored:
        cats = sorted({c for h in scored["held"].values() for c in h["counts"]} | set(EMOTIONS) | {"neutral"})
        cats = [c for c in (*EMOTIONS, "neutral", "sleepy") if c in cats] + [
            c for c in cats if c not in (*EMOTIONS, "neutral", "sleepy")
        ]
        lines.append("  held expression -> frames per label (rows: truth)")
        lines.append("    " + " " * 9 + "".join(f"{c[:8]:>9s}" for c in cats))
        for emotion, h in scored["held"].items():
            lines.append("    " + f"{emotion:9s}" + "".join(f"{h['counts'].get(c, 0):9d}" for c in cats))
        lines.append(f"  held expression -> quadrant of its mean VA (neutral: within {NEUTRAL_RADIUS} of the origin)")
        lines.append("    " + " " * 9 + "".join(f"{q:>9s}" for q in QUADRANT_NAMES) + "   mean (V, A)")
        for emotion, h in scored["held"].items():
            row = "".join(
                f"{'x' if h['quadrant'] == q else ('.' if h['true_quadrant'] != q else 'o'):>9s}"
                for q in QUADRANT_NAMES
            )
            lines.append("    " + f"{emotion:9s}" + row + f"   ({h['va'][0]:+.2f}, {h['va'][1]:+.2f})")
        lines.append(
            f"  held: label right {scored['held_label_correct']}/6, quadrant right {scored['held_quadrant_correct']}/6 "
            "(x = read, o = truth when missed)"
        )
    rho = "  ".join(
        f"{k[4:]} {'n/a' if scored.get(k) is None else f'{scored[k]:.3f}'}"
        for k in ("rho_valence", "rho_arousal")
        if k in scored
    )
    lines.append(f"  sweeps Spearman rho: {rho}")
    return "\n".join(lines)


TARGETS = {
    "still_edr_max": 0.02,
    "expr_over_twitch_avatar": 2.0,
    "expr_over_twitch_robot": 1.5,
    "held_quadrant_min_avatar": 5,
    "rho_min": 0.9,
    "ms_per_frame_max": 5.0,
}
"""The targets the default backend is held to (docs/metrics.md)."""


def _face_checks(face: str, s: dict, formable: list[str] | None) -> list[tuple[str, str, bool]]:
    """``(face, check, ok)`` of one backend's scores ``s`` on one face against :data:`TARGETS`."""
    robot = face == "robot"
    e = s["edr"]
    ratio = (e["expressions"] or 0.0) / max(e["twitch"] or 0.0, 1e-6)
    need = TARGETS["expr_over_twitch_robot" if robot else "expr_over_twitch_avatar"]
    checks = [
        (face, f"still EDR {e['still']:.4f} <= {TARGETS['still_edr_max']}", e["still"] <= TARGETS["still_edr_max"]),
        (face, f"expressions/twitch {ratio:.1f} >= {need}", ratio >= need),
    ]
    if robot:
        missed = [x for x in (formable or []) if s["held"][x]["label"] != x]
        checks.append((face, f"formable {formable} recognised (missed {missed})", not missed))
    else:
        n, need_n = s["held_quadrant_correct"], TARGETS["held_quadrant_min_avatar"]
        checks.append((face, f"held quadrant {n}/6 >= {need_n}", n >= need_n))
    for k in ("rho_valence", "rho_arousal"):
        v = s.get(k)
        text = f"{k} {v if v is None else round(v, 3)} >= {TARGETS['rho_min']}"
        checks.append((face, text, v is not None and v >= TARGETS["rho_min"]))
    ms, most = s["ms_per_frame"], TARGETS["ms_per_frame_max"]
    checks.append((face, f"{ms:.3f} ms/frame <= {most}", ms <= most))
    return checks


def targets_report(results: dict, backends: dict) -> dict:
    """Each backend against :data:`TARGETS` on every face; the robot is held to the expressions it can form."""
    formable = None
    if "robot_formability" in results:
        formable = [e for e, r in results["robot_formability"]["expressions"].items() if r["formed"]]
    out: dict[str, Any] = {"backends": {}}
    lines = ["", "Targets:"]
    for name in backends:
        checks = [c for face, per in results["faces"].items() for c in _face_checks(face, per[name], formable)]
        passed = all(ok for *_, ok in checks)
        out["backends"][name] = {"passed": passed, "checks": [{"face": f, "check": c, "ok": ok} for f, c, ok in checks]}
        lines.append(f"  {name}: {'ALL MET' if passed else 'NOT ALL MET'}")
        lines += [
            f"    {'ok  ' if ok else 'FAIL'} {f:9s} {c}"
            for f, c, ok in checks
            if not ok or name == next(iter(backends))
        ]
    out["text"] = "\n".join(lines)
    return out
