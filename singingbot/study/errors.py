"""The study's typed error (reported by the CLI as one line, exit code 2)."""

from singingbot.errors import SingingBotError


class StudyInputError(SingingBotError):
    """A runs folder, study folder, responses database or responses CSV is missing, malformed or unusable."""
