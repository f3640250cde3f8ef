"""Audio and video file input/output shared by sources, sim and metrics."""
