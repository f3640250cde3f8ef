"""The paper's baselines, one :class:`~singingbot.baselines.base.Baseline` per file (each file's ``PLUGIN``)."""
