"""Number formatting shared by the generated MJCF and OBJ text (5 decimals, trailing zeros dropped).

MuJoCo parses the same decimal text to the same float32 whether it stands in an XML attribute or an OBJ
``v`` line, so a mesh moved from an inline ``vertex`` list to an asset file compiles bit for bit the same.
"""

import numpy as np


def fmt(a: np.ndarray, digits: int = 5) -> str:
    """Space-separated numbers of ``a`` (any shape, flattened), ``digits`` decimals, trailing zeros dropped."""
    return " ".join(
        f"{x:.{digits}f}".rstrip("0").rstrip(".") if "." in f"{x:.{digits}f}" else f"{x}" for x in np.ravel(a)
    )


def vec(a: np.ndarray | tuple) -> str:
    """A vector (or any array) as MJCF attribute text, 5 decimals."""
    return fmt(np.asarray(a, dtype=float), 5)
