# Benchmark programs (speed) live here; scenes and results in benchmarks/<name>/.
