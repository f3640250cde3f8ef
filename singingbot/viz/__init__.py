"""Visualisation: rerun recordings of robot runs (:mod:`singingbot.viz.rerun_log`)."""
