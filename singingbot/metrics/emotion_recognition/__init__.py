"""Emotion recognition for EDR: face -> (valence, arousal, category) per frame.

Backends are one file each in :mod:`~singingbot.metrics.emotion_recognition.backends`, listed by
:mod:`~singingbot.metrics.emotion_recognition.registry` and chosen with ``--emotion-backend``: ``facs`` (offline
default: MediaPipe's blendshapes -> FACS action units -> EMFACS prototypes -> circumplex VA), ``fer`` (offline
7-class CNN placed in the valence-arousal plane) and ``hsemotion`` (paper-comparable, a user-supplied ONNX file).
Pixel backends satisfy :class:`~singingbot.metrics.emotion_recognition.recognizer.EmotionRecognizer`; blendshape
backends set ``reads_blendshapes = True`` and score a clip with ``predict_clip(weights, times)``.
"""
