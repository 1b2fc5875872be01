"""patterns: bodice block drafting and pattern export from scan measurements.

This stage is not built yet (see the project's issues); it exposes no API.
"""

__all__: list[str] = []
