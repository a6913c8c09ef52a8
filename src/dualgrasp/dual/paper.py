"""The paper's published numbers (section 5, Fig. 8) and our reconstruction's (docs/method.md#paper-simulation).

Reports and the demo print these beside what dualgrasp computes, so a reader sees the
reproduction and its one honest residual (the 60-degree GSI: 0.3808 printed, 0.3765 here).

Examples
--------
>>> PAPER["angles"][30.0]["ogp"], PAPER["angles"][60.0]["gsi"]
(7.62, 0.3808)
"""

from __future__ import annotations

from typing import Any

__all__ = ["PAPER", "SHAPE_NAME", "RESIDUAL_NOTE"]

SHAPE_NAME = "paper-quadrangle"

#: Section 5 of the paper: perimeter 19.33; OGP and GSI at 30 and 60 degrees; three
#: graspable sections at 60 degrees; GSI discontinuous at 6.00 and 11.35.
PAPER: dict[str, Any] = {
    "perimeter": 19.33,
    "angles": {
        30.0: {"ogp": 7.62, "gsi": 0.1354, "sections": 1, "jumps": []},
        60.0: {"ogp": 6.54, "gsi": 0.3808, "sections": 3, "jumps": [6.00, 11.35]},
    },
}

RESIDUAL_NOTE = (
    "The paper's figure of the object is lost; the object was reconstructed from the paper's "
    "other numbers (docs/method.md#paper-simulation). The GSI at the larger angle is then predicted about "
    "one percent below the printed value (the relative difference column), and no reading of "
    "the GSI formula that we tried does better."
)
