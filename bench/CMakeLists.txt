# Benchmarks (Google Benchmark) arrive with the compositing work (issue #5).
