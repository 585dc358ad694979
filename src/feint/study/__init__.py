"""Work over many plans: the resumable parameter sweep of the factor study (thesis ch. 4) and its
analysis, and the ambush game over many plans of a method. Imports core, the kernels, evaluation
and planning.
"""
