//! Benchmark helpers (filled below).
