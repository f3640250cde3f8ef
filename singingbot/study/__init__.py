"""The paper's user study (Table II) as a tool: a clip kit, a web survey backed by SQLite, and the report.

Data flow: ``runs/<method>/<song>.mp4`` -> :func:`make_study` (excerpts with audio, anonymous names,
``manifest.json`` kept beside -- not inside -- the served ``media/`` folder) -> :func:`create_app`
(consent, 16 rated clips per participant, one SQLite transaction per answer) -> :func:`load_ratings`
-> :func:`table2` / :func:`criterion_tests` -> Markdown, JSON, CSV and a plot.
"""

from singingbot.study.errors import StudyInputError
from singingbot.study.kit import make_study
from singingbot.study.manifest import Manifest, Question, read_manifest
from singingbot.study.ratings import Ratings, load_ratings, read_ratings_csv, write_ratings_csv
from singingbot.study.stats import CRITERIA, criterion_tests, holm, table2

__all__ = [
    "CRITERIA",
    "Manifest",
    "Question",
    "Ratings",
    "StudyInputError",
    "criterion_tests",
    "holm",
    "load_ratings",
    "make_study",
    "read_manifest",
    "read_ratings_csv",
    "table2",
    "write_ratings_csv",
]
