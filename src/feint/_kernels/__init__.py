"""The numba kernels on plain arrays: the random stream, the spacing geometry and eq. 3.1 that
the checker, the metric and the generators share, Algorithm 3.1 (thesis §3.3.2) and the
annealer. Imports only core.
"""
