//! End-to-end scenarios live in this package's tests; the library is empty.
