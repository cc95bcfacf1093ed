//! The Rust examples (`examples/*.rs`) run as tests: each asserts its own outcome.

#[path = "../examples/gjk_packing.rs"]
mod gjk_packing;
#[path = "../examples/listing1.rs"]
mod listing1;
#[path = "../examples/psuper_packing.rs"]
mod psuper_packing;

#[test]
fn listing1_sphere_rests_with_the_static_overlap() {
    listing1::main();
}

#[test]
fn psuper_packing_settles() {
    psuper_packing::main();
}

#[test]
fn gjk_packing_settles() {
    gjk_packing::main();
}
