import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

DEG = math.pi / 180.0


@pytest.fixture(scope="session")
def mars_earth():
    """Thesis Table 2.3: the Mars wheel and its Earth twin (A = 2.644, B = 5, C = 8, as printed)."""
    from rftcore import Conditions, four_spoke

    a, b, c = 2.644, 5.0, 8.0
    mars = (four_spoke(150 * DEG, 0.1), Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5))
    earth = (
        four_spoke(150 * DEG, 0.5),
        Conditions(omega=math.sqrt(a / b) * 25 * DEG, mass=400.0, width=0.064, gravity=9.81, drawbar=c * a * 0.5),
    )
    return mars, earth
