"""Scenarios: the TOML schema, the builders of each section type, and the shipped scenario files."""
