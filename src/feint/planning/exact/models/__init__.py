"""The declarative exact models: Models 2.1 and 2.2 (thesis §2.4) over arcs or over edges, and their
CP-SAT counterpart. They declare; they never solve.
"""
