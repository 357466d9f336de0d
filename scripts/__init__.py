"""Scripts of the repository (a package, so tests and benchmarks import them as ``scripts.…``)."""
