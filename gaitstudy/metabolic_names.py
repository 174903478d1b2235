"""Names of the seven metabolic energy models of chapter V, importable without CasADi (the report
reads them; the models themselves are gaitstudy.metabolics, whose ``original.MODELS`` holds the six
muscle models in this order)."""

MUSCLE_MODELS = ("umberger", "bhargava", "houdijk", "lichtwark", "minetti", "margaria")
MODELS = MUSCLE_MODELS + ("kim",)
