"""Shipped scenario data (installed as ``cvtsc_bench.scenarios``): one folder per scenario."""
