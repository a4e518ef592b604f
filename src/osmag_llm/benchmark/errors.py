"""The benchmark generator's error: one line naming the map / option / element."""


class BenchmarkError(ValueError):
    """A benchmark that cannot be made (bad option, unusable map, output refused) or that failed its own check."""
