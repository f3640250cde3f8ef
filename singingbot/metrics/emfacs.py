"""The six basic emotions as FACS action-unit sets (EMFACS prototypes), and their valence-arousal coordinates.

Prototypes: the EMFACS emotion predictions of Friesen & Ekman (1983), *EMFACS-7: Emotional Facial Action
Coding System* (unpublished manual, UCSF), in the form tabulated by Lucey et al. (2010), "The Extended
Cohn-Kanade Dataset (CK+)", CVPR Workshops, Table 1 ("emotion description in terms of facial action
units"): happiness 6+12; sadness 1+4+15; surprise 1+2+5B+26; fear 1+2+4+5+7+20+26; anger 4+5+7+23;
disgust 9+15+16. ``VARIANTS`` are further AUs the EMFACS tables accept for the same emotion (its
alternative combinations, e.g. disgust 10+17, anger 17+24, surprise and fear with 25 or 27 instead of
26, sadness 6+15 and 11+15, happiness with 25/26) and so do not count against it.

Valence-arousal coordinates: :mod:`singingbot.metrics.va_table` (Russell & Mehrabian 1977) for the six;
``sleepy`` (drooping lids, AU 43 partial: the low-arousal end of the circumplex, Russell 1980) uses the
same source's *sleepy* term. See docs/metrics.md for the caveats on those numbers.
"""

PROTOTYPES: dict[str, dict[int, float]] = {
    "happy": {6: 0.8, 12: 0.8},
    "sad": {1: 0.8, 4: 0.6, 15: 0.8},
    "surprise": {1: 0.8, 2: 0.8, 5: 0.4, 26: 0.6},
    "fear": {1: 0.8, 2: 0.6, 4: 0.6, 5: 0.8, 7: 0.5, 20: 0.8, 26: 0.4},
    "angry": {4: 0.9, 5: 0.6, 7: 0.7, 23: 0.8},
    "disgust": {9: 0.8, 15: 0.6, 16: 0.5},
}
"""Emotion -> ``{AU: intensity}`` of its EMFACS prototype (intensities: B ~ 0.4, C-D ~ 0.6-0.8, E ~ 1)."""

VARIANTS: dict[str, frozenset[int]] = {
    "happy": frozenset({25, 26, 7}),
    "sad": frozenset({6, 11, 17, 43}),
    "surprise": frozenset({25, 27}),
    "fear": frozenset({25, 27}),
    "angry": frozenset({10, 17, 24, 25, 26}),
    "disgust": frozenset({10, 17, 25, 26, 4, 6, 7}),
}
"""Emotion -> AUs its EMFACS alternatives add (they count neither for nor against it)."""

EMOTIONS: tuple[str, ...] = tuple(PROTOTYPES)

COMBINATIONS: dict[str, tuple[dict[int, float], ...]] = {
    "happy": (PROTOTYPES["happy"], {12: 0.8}),
    "sad": (PROTOTYPES["sad"], {1: 0.8, 4: 0.6, 15: 0.4, 17: 0.6}, {11: 0.6, 17: 0.6}),
    "surprise": (PROTOTYPES["surprise"],),
    "fear": (PROTOTYPES["fear"], {1: 0.8, 2: 0.6, 4: 0.6, 5: 0.8}, {5: 0.8, 20: 0.8}),
    "angry": (
        PROTOTYPES["angry"],
        {4: 0.9, 5: 0.6, 7: 0.7, 17: 0.6, 23: 0.8},
        {4: 0.9, 5: 0.6, 7: 0.7, 10: 0.6, 23: 0.8},
    ),
    "disgust": (PROTOTYPES["disgust"], {9: 0.8, 17: 0.6}, {10: 0.8, 17: 0.6}, {10: 0.8}),
}
"""Emotion -> the EMFACS AU combinations that predict it, prototype first (Ekman, Friesen & Hager 2002, *Facial
Action Coding System: Investigator's Guide*, the EMFACS emotion-prediction table: happiness 6+12, 12; sadness
1+4+15, 1+4+15B+17, 11+17; fear 1+2+4+5+7+20+26 (CK+), 1+2+4+5, 5+20; anger 4+5+7+23, 4+5+7+17+23, 4+5+7+10+23;
disgust 9+15+16, 9+17, 10+17, 10). Intensities: the prototype's for its AUs, C (0.6) for an AU a
combination adds, B (0.4) where the table says B; chosen here, not tabulated. Combinations that differ only in
AUs with no ARKit shape or in the mouth opening (25/26/27) are not listed twice."""
