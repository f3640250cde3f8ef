"""Which song, excerpt and method each question shows: methods balanced, one excerpt per song for every method."""

from dataclasses import dataclass

import numpy as np

from singingbot.study.errors import StudyInputError


@dataclass(frozen=True)
class PlannedClip:
    """One question before its clip is cut: the song, the method and the excerpt start (seconds)."""

    song: str
    method: str
    start_s: float
    block: int


def plan_questions(
    methods: tuple[str, ...],
    durations: dict[str, float],
    *,
    questions: int,
    clip_s: float,
    fps: dict[str, float] | None = None,
    seed: int = 0,
) -> list[PlannedClip]:
    """Balanced question plan.

    The questions come in blocks of one excerpt shown once by every method, so each method is rated
    ``questions / len(methods)`` times on exactly the same excerpts (song differences cancel out of
    the method comparison). Blocks take distinct songs while there are enough; a song used again gets
    another excerpt. The final order is shuffled so a question's number says nothing about its method.

    Parameters
    ----------
    methods : method names
    durations : song stem -> usable video length in seconds
    questions : total questions, a multiple of ``len(methods)``
    clip_s : excerpt length in seconds
    fps : song stem -> frame rate the excerpt starts are rounded down to (default 30 fps)
    seed : seeds the song choice, the excerpt starts and the order

    Returns
    -------
    list of PlannedClip, ``questions`` long, in presentation-neutral (shuffled) order
    """
    m = len(methods)
    if questions < m or questions % m:
        raise StudyInputError(
            f"--questions {questions}: must be a positive multiple of the {m} methods ({', '.join(methods)}) "
            "so every method is rated equally often"
        )
    rng = np.random.default_rng(seed)
    songs = sorted(durations)
    n_blocks = questions // m
    order = list(rng.permutation(len(songs)))
    chosen = [songs[order[b % len(songs)]] for b in range(n_blocks)]
    plan = []
    for block, song in enumerate(chosen):
        room = max(0.0, durations[song] - clip_s)
        rate = (fps or {}).get(song, 30.0)
        start = float(np.floor(rng.uniform(0.0, room) * rate) / rate) if room > 0 else 0.0
        plan.extend(PlannedClip(song, method, start, block) for method in methods)
    return [plan[i] for i in rng.permutation(len(plan))]
