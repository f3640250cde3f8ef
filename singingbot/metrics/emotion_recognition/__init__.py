"""Emotion recognition for EDR: face -> (valence, arousal, category) per frame.

Backends (:mod:`~singingbot.metrics.emotion_recognition.registry`, chosen with ``--emotion-backend``):
:class:`~singingbot.metrics.emotion_recognition.backends.facs.FacsEmotion` (offline default: MediaPipe's blendshapes ->
FACS action units -> EMFACS prototypes -> circumplex VA), :class:`~singingbot.metrics.emotion_recognition.backends.fer.FerEmotion`
(offline 7-class CNN placed in the valence-arousal plane) and
:class:`~singingbot.metrics.emotion_recognition.backends.hsemotion.HSEmotionVA` (paper-comparable, a user-supplied ONNX
file). Pixel backends satisfy :class:`~singingbot.metrics.emotion_recognition.recognizer.EmotionRecognizer`;
blendshape backends set ``reads_blendshapes = True`` and score a clip with ``predict_clip(weights, times)``.
"""
