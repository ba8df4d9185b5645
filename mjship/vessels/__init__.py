"""Vessels: one subpackage per vessel."""
