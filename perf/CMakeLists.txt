# Benchmarks: added below.
