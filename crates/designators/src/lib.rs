//! prospect-designators: see ARCHITECTURE.md.
