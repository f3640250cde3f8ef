"""The built-in metrics of ``singingbot eval``, one :class:`~singingbot.metrics.metric.Metric` per file."""
