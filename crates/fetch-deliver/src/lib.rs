//! prospect-fetch-deliver: see ARCHITECTURE.md.
