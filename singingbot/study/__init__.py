"""The paper's user study (Table II) as a tool: a clip kit, a web survey backed by SQLite, and the report.

Data flow: ``runs/<method>/<song>.mp4`` -> :func:`make_study` (excerpts with audio, anonymous names,
``manifest.json`` kept beside -- not inside -- the served ``media/`` folder) -> :func:`create_app`
(consent, 16 rated clips per participant, one SQLite transaction per answer) -> :func:`load_ratings`
-> :func:`table2` / :func:`criterion_tests` -> Markdown, JSON, CSV and a plot.
"""

import importlib
from typing import Any

# Imported on first use: the web server needs none of the video or statistics stack (scipy, PyAV).
_EXPORTS = {
    "CRITERIA": "stats",
    "Manifest": "manifest",
    "Question": "manifest",
    "Ratings": "ratings",
    "StudyInputError": "errors",
    "criterion_tests": "stats",
    "holm": "stats",
    "load_ratings": "ratings",
    "make_study": "kit",
    "read_manifest": "manifest",
    "read_ratings_csv": "ratings",
    "table2": "stats",
    "write_ratings_csv": "ratings",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:  # noqa: ANN401
    if name not in _EXPORTS:
        raise AttributeError(f"module 'singingbot.study' has no attribute {name!r}")
    return getattr(importlib.import_module(f"singingbot.study.{_EXPORTS[name]}"), name)
