//! A warm step allocates nothing (issue 18): a counting global allocator around 200 steps of a
//! settled bed of 1,000 spheres in a box of walls (no contact forming or breaking), on one thread
//! and on two. One test in this binary, so that no other test allocates meanwhile.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use sudodem::collider::BoundFunctor;
use sudodem::prelude::*;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTER: Counting = Counting;

/// A simple-cubic block of 10 × 10 × 10 touching spheres on a wall, settled under gravity.
fn bed() -> Scene<D3> {
    let mut s: Scene<D3> = Scene::new();
    let f = FrictMat { young: 1e7, poisson: 0.3, friction_angle: 0.5, density: 2600.0, ..Default::default() };
    let m = s.add_material(Material::Frict(f)).unwrap();
    let r = 0.005;
    // a box of walls holding the slightly overlapping lattice together
    let side = 20.0 * r * 0.998;
    for (pos, axis, sense) in [(0.0, 0, 1), (side, 0, -1), (0.0, 1, 1), (side, 1, -1), (0.0, 2, 1), (side, 2, -1)] {
        s.add_body(sudodem::utils::wall3(pos, axis, sense, m).unwrap()).unwrap();
    }
    for i in 0..10 {
        for j in 0..10 {
            for k in 0..10 {
                let c = Vec3::new((2 * i + 1) as Real, (2 * j + 1) as Real, (2 * k + 1) as Real) * (r * 0.998);
                s.add_sphere(c, r, m).unwrap();
            }
        }
    }
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall)],
        -0.1,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::SphereSphere, GeomFunctor::WallSphere],
        vec![PhysFunctor::Frict],
        vec![LawFunctor::CundallStrack],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.3, [0.0, 0.0, -9.81])));
    s.dt = 1e-5;
    s
}

#[test]
fn a_warm_step_allocates_nothing() {
    for threads in [1, 2] {
        sudodem::parallel::set_num_threads(threads).unwrap();
        let mut s = bed();
        s.run(3000).unwrap(); // settle: the contacts all exist, the lists have their sizes
        let real = s.interactions.list.iter().filter(|i| i.is_real()).count();
        assert!(real > 2500, "the bed is in contact ({real} contacts)");
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        s.run(200).unwrap();
        let during = ALLOCATIONS.load(Ordering::SeqCst) - before;
        let after = s.interactions.list.iter().filter(|i| i.is_real()).count();
        assert_eq!(after, real, "no contact formed or broke ({threads} threads)");
        assert_eq!(during, 0, "{during} allocations in 200 warm steps on {threads} thread(s)");
    }
}
