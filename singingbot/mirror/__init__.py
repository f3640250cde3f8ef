"""``singingbot mirror``: a face in front of a camera (or a video fed in real time) drives the head live.

Data flow, one frame at a time: frame source (:mod:`singingbot.sources.live`) -> MediaPipe
(:mod:`singingbot.sources.live.face`) -> causal smoothing (:mod:`singingbot.smoothing.causal`) ->
BS2Action (:mod:`singingbot.mapping.bs2action`) -> safety layer -> robot. See :mod:`.runtime`.
"""
