//! The integration tests, as one binary (one link, one monomorphisation of each simulation
//! type the tests build): a module per topic. The allocation counter is a binary of its own
//! (`tests/allocations.rs`: it installs a global allocator).
//!
//! Run one topic with `cargo test --release --test it -- <module>::`.

mod common;

mod accuracy;
mod checkpoint;
mod cli;
mod conservation;
mod cracks;
mod damage;
mod determinism;
mod effects;
mod errors;
mod fissures;
mod fracture;
mod free_surfaces;
mod fuzz_checkpoint;
mod fuzz_corpus;
mod fuzz_scene;
mod heterogeneity;
mod kernels;
mod neighbours;
mod packing;
mod peers;
mod rock_tests;
mod scenes;
mod shielding;
mod specimens;
mod stability;
mod validation;
