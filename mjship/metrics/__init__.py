"""Metrics of logged runs: track keeping, manoeuvres (turning circle, zig-zag)."""
