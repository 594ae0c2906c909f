//! The `prospect` command line.
fn main() {}
