"""Source kinds, one file each (see :mod:`singingbot.sources.source_kind`)."""
