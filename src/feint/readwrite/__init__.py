"""Files in and out: OpenStreetMap extracts in; ground-station missions (QGroundControl, MAVLink
WPL), GeoJSON, KML and CSV out. Imports core and evaluation.
"""
