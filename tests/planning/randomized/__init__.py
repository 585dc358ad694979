"""The randomized method: Algorithm 3.1 (test_paths) and the annealer (test_anneal)."""
