"""What a plan is worth: the one checker, the one metric (thesis eq. 3.1), the observers and the
adversaries that name the reference (§3.2), plan comparison and the flight check (§4.2). Imports
core and the kernels.
"""
