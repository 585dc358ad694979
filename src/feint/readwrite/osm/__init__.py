"""Real streets in: an OpenStreetMap extract becomes a scenario (thesis §2.2; docs/formats.md
§9).

**Reading.** An ``.osm.pbf`` file is read by pyrosm, an ``.osm`` XML file by osmnx; both work
offline. The ways of a drivable highway class (:data:`DRIVABLE`) become an undirected street
graph on their OSM nodes, laid on the local frame of the data's centre (:mod:`feint.core.geo`).
Only the largest connected network is kept: the convoy's routes and the recursive stages need one.

**E1 of similar length** (§2.2, Figs 2-1 to 2-4). *Anchors* are the street ends and junctions,
the nodes where a street's class or name changes, and the points the mission names. Anchors
joined by a stretch shorter than ``merge`` become one node at their centroid (the two
carriageways of a boulevard, the corners of one crossing). Each stretch of arc length L between
anchors becomes max(1, round(L / ``edge_length``)) equal edges along its polyline.

**Em.** Streets of the classes in ``military`` (default :data:`MILITARY`: motorways, trunk,
primary and secondary roads and their links, the roads built for heavy traffic) are military.

**The mission.** The reference p_r is the convoy's shortest route over Em between two points.
The deception routes are the shortest routes over Em between the same ends that share no edge
with the reference (Yen's k shortest paths), each at most ``detour`` times the reference's length
and running at most ``overlap`` of its length within ``corridor`` metres of the reference or of
an earlier deception route. An area of interest is the street node
nearest its point, renamed to the area's name.

**The modules.** :mod:`~feint.readwrite.osm.options` holds the import's options
(:class:`ImportOptions`, the one place of their defaults) and reads the mission's points;
:mod:`~feint.readwrite.osm.extract` reads the extract; :mod:`~feint.readwrite.osm.streets`
builds the street graph and E1; :mod:`~feint.readwrite.osm.routes` finds the convoy's routes;
:mod:`~feint.readwrite.osm.importer` puts the scenario together (:func:`import_osm`). The names
below are importable from here, each module loaded when first used, so that the command line
reads the options without loading networkx.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from feint.core.lazy import lazy_exports

#: public name → the submodule that defines it
_EXPORTS: dict[str, str] = {
    "DRIVABLE": ".options",
    "MILITARY": ".options",
    "AreaSpec": ".options",
    "ImportOptions": ".options",
    "Point": ".options",
    "parse_area": ".options",
    "parse_bbox": ".options",
    "parse_classes": ".options",
    "parse_point": ".options",
    "StreetTable": ".extract",
    "read_osm": ".extract",
    "ATTRIBUTION": ".importer",
    "ImportReport": ".importer",
    "import_osm": ".importer",
}

if TYPE_CHECKING:
    from feint.readwrite.osm.extract import StreetTable, read_osm
    from feint.readwrite.osm.importer import ATTRIBUTION, ImportReport, import_osm
    from feint.readwrite.osm.options import (
        DRIVABLE,
        MILITARY,
        AreaSpec,
        ImportOptions,
        Point,
        parse_area,
        parse_bbox,
        parse_classes,
        parse_point,
    )


__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)


__all__ = [
    "ATTRIBUTION",
    "DRIVABLE",
    "MILITARY",
    "AreaSpec",
    "ImportOptions",
    "ImportReport",
    "Point",
    "StreetTable",
    "import_osm",
    "parse_area",
    "parse_bbox",
    "parse_classes",
    "parse_point",
    "read_osm",
]
