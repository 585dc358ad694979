"""The randomized methods (thesis ch. 3): Algorithm 3.1 (§3.3.2) scored by eq. 3.1, and the
disclosure-aware annealer, behind one dispatcher.
"""
