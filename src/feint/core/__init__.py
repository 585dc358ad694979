"""The domain: the scenario (thesis §2.2), the environment and its graph, the plan, the method
params and results, errors, tolerances, the geodetic frame, and the strict file reader and atomic
writer. Imports nothing else of feint.
"""
