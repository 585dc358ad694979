"""The domain: the scenario (thesis §2.2) with its parts and the file's schema and rules, the
environment and its graph, the plan, the method params and results, errors, tolerances, the
geodetic frame, the one clock, the report shape, and the strict file reader and atomic writer.
Imports nothing else of feint.
"""
