"""What the tests and the benchmarks share — seeded generators (random automata, the
transfer line, random plant/spec pairs) and the oracles' adapters (libFAUDES,
scikit-fuzzy) — so that neither imports the other (tests/test_architecture.py checks
it).  Oracles are test tools, never runtime dependencies of des-auv."""
