//! No heap allocation in the step loop once the buffers have grown (issue 5): a counting global
//! allocator, a fracturing specimen with every kind of pass active, steps 4.. counted.
#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`

use iksph::paper::Compression;
use iksph::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
static COUNTING: AtomicBool = AtomicBool::new(false);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new: usize) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_after_the_first_allocate_nothing() {
    // 4 966 particles: above the serial threshold, so the parallel passes run too.
    let test = Compression::single_flaw(0.05 / 50.0);
    let (mut sim, _) = test.build().unwrap();
    sim.run_steps(3).unwrap();
    COUNTING.store(true, Ordering::SeqCst);
    sim.run_steps(200).unwrap();
    COUNTING.store(false, Ordering::SeqCst);
    let n = ALLOCS.load(Ordering::SeqCst);
    println!("allocations in 200 steps: {n}");
    assert_eq!(n, 0, "{n} allocations in 200 steps");

    // The same with a neighbour rebuild every step (no Verlet skin).
    let (specimen, _) = test.specimen().unwrap();
    let [b, t] = iksph::loading::compression_platens(&specimen, test.platen_speed, 1e-5).unwrap();
    let mut sim = Simulation::builder(specimen.clone())
        .material(Material::elastic(test.rock).with_failure(test.strength))
        .coupling(StressDegradation)
        .wall(b)
        .wall(t)
        .verlet_skin(0.0)
        .effects((
            ArtificialViscosity::new(0.3, 0.3).unwrap(),
            CrackContact::default(),
            ArtificialStress::default(),
            Xsph::default(),
        ))
        .build()
        .unwrap();
    sim.run_steps(3).unwrap();
    ALLOCS.store(0, Ordering::SeqCst);
    COUNTING.store(true, Ordering::SeqCst);
    sim.run_steps(100).unwrap();
    COUNTING.store(false, Ordering::SeqCst);
    let n = ALLOCS.load(Ordering::SeqCst);
    println!(
        "allocations in 100 steps with rebuilds: {n}, rebuilds {}",
        sim.neighbour_rebuilds()
    );
    assert!(sim.neighbour_rebuilds() >= 100);
    assert_eq!(n, 0, "{n} allocations in 100 rebuilding steps");

    // Dummy-wall platens: the dummy grids and weights are rebuilt every step in place.
    let [b, t] = iksph::loading::compression_platens(&specimen, test.platen_speed, 1e-5).unwrap();
    let mut sim = Simulation::builder(specimen)
        .material(Material::elastic(test.rock).with_failure(test.strength))
        .wall(b.with_model(WallModel::Dummy))
        .wall(t.with_model(WallModel::Dummy))
        .hourglass_control(5.0)
        .effects((ArtificialViscosity::new(0.3, 0.3).unwrap(),))
        .build()
        .unwrap();
    sim.run_steps(3).unwrap();
    ALLOCS.store(0, Ordering::SeqCst);
    COUNTING.store(true, Ordering::SeqCst);
    sim.run_steps(200).unwrap();
    COUNTING.store(false, Ordering::SeqCst);
    let n = ALLOCS.load(Ordering::SeqCst);
    println!("allocations in 200 steps with dummy walls: {n}");
    assert_eq!(n, 0, "{n} allocations in 200 steps with dummy walls");
}
