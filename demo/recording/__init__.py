"""What a case leaves behind: frame records, CSV, videos, timeline plots, metrics."""
