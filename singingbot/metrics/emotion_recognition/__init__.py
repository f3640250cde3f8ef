"""Emotion recognition for EDR: face -> (valence, arousal, category) per frame.

Backends: :class:`~singingbot.metrics.emotion_recognition.hsemotion.HSEmotionVA` (paper-comparable, a
user-supplied ONNX file) and :class:`~singingbot.metrics.emotion_recognition.fer.FerEmotion` (offline
7-class model placed in the valence-arousal plane). Both satisfy
:class:`~singingbot.metrics.emotion_recognition.recognizer.EmotionRecognizer`.
"""
