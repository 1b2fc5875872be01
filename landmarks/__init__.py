"""landmarks: the study's 15 upper-body landmarks, body-shape groups and
measurements, found on the B-spline section curves of :mod:`surfacing`.

This stage is not built yet (see the project's issues); it exposes no API.
"""

__all__: list[str] = []
