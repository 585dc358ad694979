"""The methods that turn a scenario into a plan: the method table, the randomized generators (thesis
ch. 3), the exact models and drivers (ch. 2), the recursive algorithms (§2.3), the game (§3.2),
temporal spacing (Model 2.3) and the finishing step every method shares. Imports core, the
kernels and evaluation.
"""
