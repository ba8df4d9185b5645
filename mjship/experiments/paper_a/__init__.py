"""Paper A (Tytus high-gain heading control, LOS guidance): analysis, runs and the report."""
