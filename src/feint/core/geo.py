"""The geodetic frame of a scenario: local metres ↔ WGS84 longitude and latitude (pyproj).

A scenario with an ``origin`` (docs/formats.md §1) lays its local x (east) and y (north) metres
on an azimuthal-equidistant projection centred on that point: distances and bearings from the
origin are true, and over the few kilometres of a UAV mission the projection's distortion is
far below a metre. A scenario without an origin has no place on the Earth; exports that need
coordinates refuse it, naming the field.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from feint.core.errors import FeintError
from feint.core.scenario import Scenario


@dataclass(frozen=True)
class LocalFrame:
    """The azimuthal-equidistant frame at ``origin`` = (lat, lon) on WGS84.

    Examples
    --------
    >>> frame = LocalFrame((42.3601, -71.0942))
    >>> lon, lat = frame.to_lonlat(0.0, 0.0)
    >>> round(lat, 6), round(lon, 6)
    (42.3601, -71.0942)
    >>> x, y = frame.to_local(*frame.to_lonlat(100.0, -50.0))
    >>> round(float(x), 6), round(float(y), 6)
    (100.0, -50.0)
    """

    origin: tuple[float, float]
    _forward: Any = field(init=False, repr=False, compare=False)
    _inverse: Any = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from pyproj import CRS, Transformer

        lat, lon = self.origin
        if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
            raise FeintError("origin", f"lat, lon out of range: {self.origin!r}")
        local = CRS.from_proj4(
            f"+proj=aeqd +lat_0={lat!r} +lon_0={lon!r} +datum=WGS84 +units=m +no_defs"
        )
        object.__setattr__(
            self, "_forward", Transformer.from_crs(local, "EPSG:4326", always_xy=True)
        )
        object.__setattr__(
            self, "_inverse", Transformer.from_crs("EPSG:4326", local, always_xy=True)
        )

    def to_lonlat(self, x: Any, y: Any) -> tuple[Any, Any]:
        """Local metres (east, north) → (longitude, latitude) in degrees."""
        lon, lat = self._forward.transform(np.asarray(x, float), np.asarray(y, float))
        return lon, lat

    def to_local(self, lon: Any, lat: Any) -> tuple[Any, Any]:
        """(longitude, latitude) in degrees → local metres (east, north)."""
        x, y = self._inverse.transform(np.asarray(lon, float), np.asarray(lat, float))
        return x, y


def frame_of(scenario: Scenario, why: str = "geographic coordinates") -> LocalFrame:
    """The scenario's frame; a scenario without ``origin`` is bad input naming the field."""
    if scenario.origin is None:
        raise FeintError("origin", f"the scenario has no origin {{lat, lon}}: {why} need one")
    return LocalFrame(scenario.origin)


__all__ = ["LocalFrame", "frame_of"]
