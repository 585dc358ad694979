"""Temporal spacing by launch delays, Model 2.3 (thesis §2.4): the model declares it, the solver
runs it.
"""
