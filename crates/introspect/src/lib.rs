//! prospect-introspect: see ARCHITECTURE.md.
