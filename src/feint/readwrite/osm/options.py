"""What ``feint import osm`` takes: the mission's points and areas as text, and
:class:`ImportOptions`, the one place the import's options, their defaults and help live.

This module imports neither networkx nor NumPy, so that the command line can build its options
from :class:`ImportOptions` without loading the importer.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from feint.core.errors import FeintError

#: Highway classes a convoy's vehicles may drive (OSM ``highway=*``).
DRIVABLE = frozenset(
    {
        "motorway",
        "trunk",
        "primary",
        "secondary",
        "tertiary",
        "unclassified",
        "residential",
        "living_street",
        "road",
        "motorway_link",
        "trunk_link",
        "primary_link",
        "secondary_link",
        "tertiary_link",
    }
)

#: The default military classes (Em): the roads built for heavy traffic.
MILITARY = frozenset(
    {
        "motorway",
        "trunk",
        "primary",
        "secondary",
        "motorway_link",
        "trunk_link",
        "primary_link",
        "secondary_link",
    }
)

#: The ids the import gives nodes: n<OSM id> for crossings, s<k>-<j> along stretch k.
GENERATED = re.compile(r"^(n-?\d+|s\d+-\d+)$")


# ---------------------------------------------------------------------------------------------
# Points and areas a user names


@dataclass(frozen=True)
class Point:
    """A point of the mission: an OSM node id, or WGS84 ``lat, lon``."""

    text: str
    osm_id: int | None = None
    lat: float | None = None
    lon: float | None = None


def parse_point(text: str, field: str, label: str = "") -> Point:
    """``LAT,LON`` (degrees) or an OSM node id; a malformed one is a :class:`FeintError` naming
    ``field``, its message headed by ``label`` when given.

    Examples
    --------
    >>> parse_point("60.1652,24.9425", "reference").lat
    60.1652
    >>> parse_point("292727220", "reference").osm_id
    292727220
    """
    head = f"{label}: " if label else ""
    s = text.strip()
    if re.fullmatch(r"-?\d+", s):
        return Point(s, osm_id=int(s))
    parts = s.split(",")
    try:
        lat, lon = (float(p) for p in parts)
    except ValueError:
        raise FeintError(field, f"{head}expected LAT,LON or an OSM node id, got {text!r}") from None
    if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
        raise FeintError(field, f"{head}lat, lon out of range: {text!r}")
    return Point(s, lat=lat, lon=lon)


@dataclass(frozen=True)
class AreaSpec:
    """An area of interest to import: a node name, its point and the loiter time (s)."""

    name: str
    point: Point
    loiter: float


def parse_area(text: str, field: str = "areas") -> AreaSpec:
    """``NAME:LAT,LON:LOITER`` or ``NAME:OSMID:LOITER``.

    Examples
    --------
    >>> a = parse_area("market:60.1675,24.9525:60")
    >>> a.name, a.point.lon, a.loiter
    ('market', 24.9525, 60.0)
    """
    parts = text.split(":")
    if len(parts) != 3:
        raise FeintError(field, f"expected NAME:LAT,LON:LOITER, got {text!r}")
    name, point, loiter = (p.strip() for p in parts)
    if not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
        raise FeintError(field, f"a name of letters, digits, '_', '.', '-', got {name!r}")
    try:
        seconds = float(loiter)
    except ValueError:
        raise FeintError(field, f"{name}: loiter must be seconds, got {loiter!r}") from None
    if not (seconds >= 0 and math.isfinite(seconds)):
        raise FeintError(field, f"{name}: loiter must be >= 0, got {loiter!r}")
    return AreaSpec(name, parse_point(point, field, name), seconds)


def parse_bbox(text: str) -> tuple[float, float, float, float]:
    """``WEST,SOUTH,EAST,NORTH`` in degrees.

    Examples
    --------
    >>> parse_bbox("24.92,60.15,24.97,60.18")
    (24.92, 60.15, 24.97, 60.18)
    """
    try:
        w, s, e, n = (float(v) for v in text.split(","))
    except ValueError:
        raise FeintError("bbox", f"expected WEST,SOUTH,EAST,NORTH, got {text!r}") from None
    if not (-180 <= w < e <= 180 and -90 <= s < n <= 90):
        raise FeintError("bbox", f"expected west < east and south < north, got {text!r}")
    return (w, s, e, n)


def parse_classes(text: str) -> frozenset[str]:
    """Comma-separated highway classes.

    Examples
    --------
    >>> sorted(parse_classes("primary, secondary,"))
    ['primary', 'secondary']
    """
    return frozenset(c.strip() for c in text.split(",") if c.strip())


# ---------------------------------------------------------------------------------------------
# The options


def about(
    help: str,
    *,
    flag: str | None = None,
    metavar: str | None = None,
    parse: Callable[[str], Any] | None = None,
    nargs: int | None = None,
    multiple: bool = False,
) -> dict[str, Any]:
    """The metadata of a field of :class:`ImportOptions`: what ``feint import osm`` needs to
    offer it — its help, a flag other than ``--`` + the name with dashes, a metavar, how its
    text is read (``parse``), and whether it takes ``nargs`` values or is given ``multiple``
    times."""
    meta: dict[str, Any] = {"help": help}
    extra = {"flag": flag, "metavar": metavar, "parse": parse, "nargs": nargs}
    meta |= {k: v for k, v in extra.items() if v is not None}
    if multiple:
        meta["multiple"] = True
    return meta


def _check_number(name: str, value: float | None, low: float | None) -> None:
    """``value`` finite and > 0 (or >= ``low`` when given); None passes."""
    if value is None:
        return
    ok = math.isfinite(value) and (value >= low if low is not None else value > 0)
    if not ok:
        raise FeintError(name, f"must be {'>= 0' if low is not None else '> 0'}, got {value!r}")


def _check_integer(name: str, value: int, low: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise FeintError(name, f"must be an integer >= {low}, got {value!r}")


@dataclass(frozen=True)
class ImportOptions:
    """The options of an OSM import (:func:`feint.readwrite.osm.import_osm`), each checked on
    construction: a bad one is a :class:`FeintError` naming the field.

    ``areas`` may be given as ``NAME:LAT,LON:LOITER`` text and ``military`` as any iterable of
    classes; both are kept in their parsed form (:class:`AreaSpec`, a frozenset).

    Examples
    --------
    >>> o = ImportOptions(("60.17,24.93", "60.16,24.95"), edge_length=80.0)
    >>> o.effective_merge, o.effective_corridor, o.effective_adjacency_radius
    (20.0, 40.0, 200.0)
    >>> ImportOptions(("60.17,24.93", "60.16,24.95"), detour=0.5)
    Traceback (most recent call last):
    ...
    feint.core.errors.FeintError: detour: must be >= 1, got 0.5
    """

    reference: tuple[str, str] = field(
        metadata=about(
            "The convoy's start and end: LAT,LON or an OSM node id each, snapped to the "
            "nearest node of the military streets the convoy can drive to and from.",
            metavar="FROM TO",
            nargs=2,
        )
    )
    deception: int = field(default=2, metadata=about("K, the deception routes to generate."))
    areas: tuple[AreaSpec, ...] = field(
        default=(),
        metadata=about(
            "An area of interest (repeatable), snapped to the nearest street node.",
            flag="--area",
            metavar="NAME:LAT,LON:LOITER",
            multiple=True,
        ),
    )
    bbox: tuple[float, float, float, float] | None = field(
        default=None,
        metadata=about(
            "Keep only the streets inside, degrees.", metavar="W,S,E,N", parse=parse_bbox
        ),
    )
    edge_length: float = field(default=100.0, metadata=about("The E1 edge length aimed at, m."))
    merge: float | None = field(
        default=None,
        metadata=about(
            "Merge the crossings a stretch shorter than this joins, m (default: edge length / 4)."
        ),
    )
    military: frozenset[str] = field(
        default=MILITARY,
        metadata=about(
            "Comma-separated highway classes of Em.", metavar="CLASSES", parse=parse_classes
        ),
    )
    oneway: bool = field(
        default=False,
        metadata=about(
            "The convoy drives one-way streets one way only (off: the thesis's graph is "
            "undirected, and a military convoy is not bound by civil traffic rules)."
        ),
    )
    detour: float = field(
        default=2.0,
        metadata=about("A deception route is at most this many times the reference's length."),
    )
    overlap: float = field(
        default=0.3,
        metadata=about(
            "A deception route runs at most this share of its length near the reference or an "
            "earlier deception route."
        ),
    )
    corridor: float | None = field(
        default=None, metadata=about("Near: within this, m (default: edge length / 2).")
    )
    snap: float = field(
        default=250.0,
        metadata=about("A point farther than this from every street node is refused, m."),
    )
    name: str | None = field(
        default=None, metadata=about("The scenario's name (default: from the file's).")
    )
    agents: int = field(default=2, metadata=about("The scenario's agent count."))
    speed: float = field(default=13.5, metadata=about("The agents' speed, m/s."))
    endurance: float = field(default=1800.0, metadata=about("T_max, airborne seconds."))
    spacing: float = field(default=0.0, metadata=about("ΔT, s."))
    adjacency_radius: float | None = field(
        default=None, metadata=about("r_min, m (default: 2.5 × edge length).")
    )

    def __post_init__(self) -> None:
        # the forms a caller writes by hand (area text, a list of classes), kept parsed
        object.__setattr__(self, "military", frozenset(self.military))
        object.__setattr__(self, "reference", tuple(self.reference))
        self._check_numbers()
        self._check_mission()

    def _check_numbers(self) -> None:
        _check_number("edge_length", self.edge_length, None)
        if self.merge is not None and not (self.merge >= 0 and math.isfinite(self.merge)):
            raise FeintError("merge", f"must be >= 0, got {self.merge!r}")
        _check_integer("deception", self.deception, 0)
        if not self.detour >= 1:
            raise FeintError("detour", f"must be >= 1, got {self.detour!r}")
        if not 0 <= self.overlap <= 1:
            raise FeintError("overlap", f"must be in [0, 1], got {self.overlap!r}")
        _check_number("corridor", self.corridor, 0.0)
        _check_number("snap", self.snap, None)
        _check_number("speed", self.speed, None)
        _check_number("endurance", self.endurance, None)
        _check_number("spacing", self.spacing, 0.0)
        _check_number("adjacency_radius", self.adjacency_radius, None)

    def _check_mission(self) -> None:
        from feint.core.scenario import NAME_RE

        if self.name is not None and not NAME_RE.match(self.name):
            raise FeintError("name", f"must match [a-z0-9-]+, got {self.name!r}")
        _check_integer("agents", self.agents, 1)
        unknown = sorted(self.military - DRIVABLE)
        if unknown:
            raise FeintError("military", f"not drivable highway classes: {', '.join(unknown)}")
        areas = tuple(a if isinstance(a, AreaSpec) else parse_area(a) for a in self.areas)
        object.__setattr__(self, "areas", areas)
        names = [a.name for a in self.areas]
        if len(set(names)) != len(names):
            raise FeintError("areas", "area names must be distinct")
        generated = next((n for n in names if GENERATED.match(n)), None)
        if generated is not None:
            raise FeintError(
                "areas",
                f"{generated}: names of the form n<digits> or s<k>-<j> are the import's own",
            )
        if len(self.reference) != 2:
            raise FeintError("reference", f"expected FROM TO, got {self.reference!r}")
        for text in self.reference:
            parse_point(text, "reference")

    @property
    def ends(self) -> tuple[Point, Point]:
        """The reference's start and end as points."""
        start, end = (parse_point(text, "reference") for text in self.reference)
        return (start, end)

    @property
    def effective_merge(self) -> float:
        """``merge``, else a quarter of ``edge_length`` (m)."""
        return 0.25 * self.edge_length if self.merge is None else self.merge

    @property
    def effective_corridor(self) -> float:
        """``corridor``, else half ``edge_length`` (m)."""
        return 0.5 * self.edge_length if self.corridor is None else self.corridor

    @property
    def effective_adjacency_radius(self) -> float:
        """``adjacency_radius``, else 2.5 × ``edge_length`` (m)."""
        return 2.5 * self.edge_length if self.adjacency_radius is None else self.adjacency_radius

    @classmethod
    def from_text(cls, values: Mapping[str, Any]) -> ImportOptions:
        """The options from a command line's values: those not given (None, or no value of a
        repeatable option) keep their defaults, and text is read by each field's ``parse``."""
        parsers = {f.name: f.metadata.get("parse") for f in dataclasses.fields(cls)}
        given: dict[str, Any] = {}
        for name, value in values.items():
            if value is None or value == ():
                continue
            parse = parsers[name]
            given[name] = parse(value) if parse is not None and isinstance(value, str) else value
        return cls(**given)


def options_of(options: ImportOptions | None, changes: Mapping[str, Any]) -> ImportOptions:
    """``options`` with ``changes``, or the options of ``changes`` alone; a keyword that is no
    option is a :class:`FeintError` naming it."""
    known = {f.name for f in dataclasses.fields(ImportOptions)}
    unknown = sorted(set(changes) - known)
    if unknown:
        raise FeintError(unknown[0], "no option of the OSM import")
    if options is None:
        if "reference" not in changes:
            raise FeintError("reference", "the convoy's start and end are required")
        return ImportOptions(**changes)
    return dataclasses.replace(options, **changes) if changes else options


__all__ = [
    "DRIVABLE",
    "MILITARY",
    "AreaSpec",
    "ImportOptions",
    "Point",
    "about",
    "options_of",
    "parse_area",
    "parse_bbox",
    "parse_classes",
    "parse_point",
]
