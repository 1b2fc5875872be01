"""The bust section's choice (landmarks/bust.py)."""

import numpy as np

from landmarks.bust import _bust_row


def test_a_belly_at_the_band_end_does_not_take_the_bust():
    # prominence per section, lowest first: the belly at the band's lower end
    # is more prominent than the breast's own peak at index 6
    vals = np.array([30.0, 28.0, 22.0, 18.0, 20.0, 24.0, 26.0, 25.0, 21.0, 15.0])
    assert _bust_row(vals) == 6


def test_the_most_prominent_section_wins_otherwise():
    vals = np.array([10.0, 14.0, 20.0, 26.0, 24.0, 18.0])
    assert _bust_row(vals) == 3
    assert _bust_row(np.array([10.0, 12.0, 14.0])) == 2  # rising to the top end: kept
    assert _bust_row(np.array([14.0, 12.0, 10.0])) == 0  # falling everywhere: no interior peak
