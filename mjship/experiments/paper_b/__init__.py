"""Paper B (linear-algebra trajectory tracking): the Monte Carlo tuning of C1/C2/C3."""
