"""Figures and maps of scenarios and plans (matplotlib, folium). Imports core and evaluation."""
