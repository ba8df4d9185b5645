"""Issue 14's sea-keeping report: the limit-aware control targets measured, with verdicts."""
