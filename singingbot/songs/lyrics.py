"""Short lyric texts we wrote for the corpus, one per language; hyphens mark syllables (one per note)."""

LYRICS: dict[str, str] = {
    "en": (
        "the sun comes up and sings to me, the wind is warm, the sky is blue, I walk a-long the road with you, "
        "and all the birds are fly-ing high, we dance and laugh be-neath the moon"
    ),
    "es": (
        "can-ta el sol so-bre la mar, la lu-na bai-la con el vien-to, mi co-ra-zón es-tá con-ten-to, "
        "va-mos a can-tar jun-tos hoy"
    ),
    "fr": (
        "la lu-ne chan-te dans la nuit, le so-leil dort sur la mer, je mar-che seul au bord de l'eau, "
        "ton cœur est doux com-me le miel"
    ),
    "de": (
        "die Son-ne singt im Mor-gen-licht, der Wind ist warm und weich und klar, wir tan-zen un-ter dem Mond, "
        "mein Herz ist froh und frei"
    ),
    "it": (
        "can-ta la lu-na so-pra il mar, il ven-to por-ta la can-zo-ne, bal-lia-mo in-sie-me sot-to il sol, "
        "il mio cuo-re è fe-li-ce"
    ),
}
