"""Paper reproductions: reports, comparisons and Monte Carlo studies."""
