//! Benchmark placeholder (replaced by the stage that owns it).
fn main() {}
