"""Which clips of the benchmark corpus a reduced (``--quick``) run uses."""

from singingbot.errors import ConfigError


def spread_indices(n_clips: int, n_languages: int, n_styles: int, n_corpus: int = 40) -> list[int]:
    """Indices into a corpus whose clip ``i`` has language ``i % L`` and style ``(i // L) % S``
    (:func:`singingbot.songs.corpus.corpus_specs`): one clip per style in turn, the language rotating.

    Round ``k`` takes, for style ``s``, index ``L * (s + S * k) + (s + k) % L``; with 5 languages and
    4 styles the first four are 0 (lang 0, style 0), 6 (1, 1), 12 (2, 2), 18 (3, 3).

    Raises
    ------
    ConfigError
        More clips asked for than the corpus can give this way.
    """
    out: list[int] = []
    k = 0
    while len(out) < n_clips:
        added = False
        for s in range(n_styles):
            i = n_languages * (s + n_styles * k) + (s + k) % n_languages
            if i < n_corpus and len(out) < n_clips:
                out.append(i)
                added = True
        if not added:
            raise ConfigError(f"--n-clips {n_clips}: a {n_corpus}-clip corpus spreads to at most {len(out)} clips")
        k += 1
    return out
