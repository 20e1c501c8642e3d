//! The per-step path allocates nothing: a counting global allocator (this binary
//! only) around one right-hand-side evaluation of each formulation and one
//! evaluation of the dynamics terms, after a first evaluation has warmed every
//! workspace. The count is per thread, so the test harness's other threads do not
//! disturb it.

mod common;
use common::*;
use compound::dynamics::forces::Forces;
use compound::dynamics::Dynamics;
use compound::formulation::{BaumgarteSystem, InputSpaceSystem, OperationalSpaceSystem};
use compound::integrate::OdeSystem;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Arc;

#[path = "../benches/generated/material_loader.rs"]
mod material_loader;
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(|c| c.get());
    f();
    ALLOCATIONS.with(|c| c.get()) - before
}

/// Allocations of one right-hand-side evaluation of `sys` at `x`, after a first
/// (warm-up) evaluation.
fn rhs_allocations(sys: &mut impl OdeSystem<Error = compound::Error>, x: &[f64]) -> usize {
    let mut dx = vec![0.0; x.len()];
    sys.rhs(0.0, x, &mut dx).unwrap();
    allocations(|| sys.rhs(0.0, x, &mut dx).unwrap())
}

#[test]
fn counter_sees_an_allocation() {
    let n = allocations(|| {
        std::hint::black_box(vec![1.0f64; 16]);
    });
    assert!(n >= 1);
}

#[test]
fn one_rhs_of_each_formulation_allocates_nothing() {
    for name in ["material_loader.yaml", "spatial_loop.yaml", "four_bar.yaml"] {
        let model = load(name);
        let forces = Forces {
            elements: vec![Forces::limits_from_model(&model, 100.0, 0.01)],
        };
        let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
        let mut rng = Lcg(3);
        let qd: Vec<f64> =
            compound::formulation::qdot_from_input_velocity(&model, &q0, &rng.vec(model.ny(), 0.2))
                .unwrap();

        let mut dy = Dynamics::new(&model);
        dy.assemble_at(&model, &q0, &qd);
        assert_eq!(
            allocations(|| dy.assemble_at(&model, &q0, &qd)),
            0,
            "{name}: terms"
        );

        let mut bs = BaumgarteSystem::new(&model, &forces);
        let x = bs.initial_state(&q0, &qd);
        assert_eq!(rhs_allocations(&mut bs, &x), 0, "{name}: Baumgarte");

        let mut is = InputSpaceSystem::new(&model, &forces, &q0);
        let x = is.initial_state(&q0, &qd);
        assert_eq!(rhs_allocations(&mut is, &x), 0, "{name}: input space");

        if model.nz() > 0 {
            let mut os = OperationalSpaceSystem::new(&model, &forces, &q0).unwrap();
            let mut x = os.initial_state(&q0, &qd);
            assert_eq!(rhs_allocations(&mut os, &x), 0, "{name}: operational space");
            // the chart policy after an accepted step (no transition at the base)
            os.after_step(0.0, &mut x).unwrap();
            let n = allocations(|| {
                assert!(
                    !os.after_step(0.0, &mut x).unwrap(),
                    "{name}: no transition"
                );
            });
            assert_eq!(n, 0, "{name}: operational space after a step");
        }
    }
}

/// The articulated-body path (chains above the small-system size, closed and open):
/// the Baumgarte, input-space and operational-space RHS allocate nothing either.
#[test]
fn articulated_path_allocates_nothing() {
    for name in ["chain16_closed.urdf", "chain16_open.urdf"] {
        let model = bench_model(name);
        let forces = Forces { elements: vec![] };
        let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
        let qd = vec![0.0; model.nq()];
        let mut bs = BaumgarteSystem::new(&model, &forces);
        let x = bs.initial_state(&q0, &qd);
        assert_eq!(rhs_allocations(&mut bs, &x), 0, "{name}: Baumgarte");
        assert!(bs.used_articulated(), "{name}: the articulated path ran");
        if model.nc() == 0 {
            continue;
        }
        let mut is = InputSpaceSystem::new(&model, &forces, &q0);
        let x = is.initial_state(&q0, &qd);
        assert_eq!(rhs_allocations(&mut is, &x), 0, "{name}: input space");
        if model.nz() > 0 {
            let mut os = OperationalSpaceSystem::new(&model, &forces, &q0).unwrap();
            let x = os.initial_state(&q0, &qd);
            assert_eq!(rhs_allocations(&mut os, &x), 0, "{name}: operational space");
        }
    }
}

/// With compiled terms (`compound codegen`) the three right-hand sides allocate
/// nothing either, and they run the generated code.
#[test]
fn compiled_terms_allocate_nothing() {
    let model = load("material_loader.yaml");
    let forces = Forces {
        elements: vec![Forces::limits_from_model(&model, 100.0, 0.01)],
    };
    let terms = Arc::new(material_loader::MaterialLoader);
    let q0 = model.q_guess.clone();
    let qd = compound::formulation::qdot_from_input_velocity(&model, &q0, &[0.1; 5]).unwrap();
    let mut bs = BaumgarteSystem::new(&model, &forces);
    bs.use_compiled_terms(terms.clone()).unwrap();
    let x = bs.initial_state(&q0, &qd);
    assert_eq!(rhs_allocations(&mut bs, &x), 0, "Baumgarte");
    assert!(bs.used_compiled_terms());
    let mut is = InputSpaceSystem::new(&model, &forces, &q0);
    is.use_compiled_terms(terms.clone()).unwrap();
    let x = is.initial_state(&q0, &qd);
    assert_eq!(rhs_allocations(&mut is, &x), 0, "input space");
    let mut os = OperationalSpaceSystem::new(&model, &forces, &q0).unwrap();
    os.use_compiled_terms(terms).unwrap();
    let x = os.initial_state(&q0, &qd);
    assert_eq!(rhs_allocations(&mut os, &x), 0, "operational space");
}
