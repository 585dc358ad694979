"""The two-player game behind the mixed strategies (thesis §3.2): its flights, observations and LPs,
the equilibrium, the reports, and the game method.
"""
