"""hydroarc: Python tools for hydroarc run directories (figures and reports)."""
