"""Paper A's linear steering plants A1/A2 (Nomoto-type models)."""
