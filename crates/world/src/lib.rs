//! prospect-world: see ARCHITECTURE.md.
