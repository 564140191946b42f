//! The layer's hot path — fmi2SetReal, fmi2DoStep, fmi2GetReal on a model that itself
//! allocates nothing — allocates nothing (a counting global allocator).

use fmi2::export as x;
use fmi2::ffi::*;
use fmi2::{
    Context, Interface, InterfaceBuilder, Log, Model, ModelError, RealVar, StepOutcome, Values, Var,
};
use serde::{Deserialize, Serialize};
use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::CString;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
// SAFETY: forwards to the system allocator, counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(p, l) }
    }
}
#[global_allocator]
static A: Counting = Counting;

#[derive(Serialize, Deserialize)]
struct Gain;

fn table() -> &'static (Interface, RealVar, RealVar) {
    static T: OnceLock<(Interface, RealVar, RealVar)> = OnceLock::new();
    T.get_or_init(|| {
        let mut b = InterfaceBuilder::new("Gain", "y = 2u");
        let u = b.real(Var::real_input("u", 0.0).finite());
        let y = b.real(Var::real_output("y"));
        (b.build(), u, y)
    })
}

impl Model for Gain {
    fn interface(_: &Context) -> Result<&'static Interface, ModelError> {
        Ok(&table().0)
    }
    fn instantiate(_: &Context) -> Result<Self, ModelError> {
        Ok(Gain)
    }
    fn initialize(&mut self, _: &mut Values, _: f64, _: &mut dyn Log) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(
        &mut self,
        v: &mut Values,
        _: f64,
        _: f64,
        _: &mut dyn Log,
    ) -> Result<StepOutcome, ModelError> {
        let (_, u, y) = table();
        v.set(*y, 2.0 * v.get(*u));
        Ok(StepOutcome::Completed)
    }
}

#[test]
fn set_step_get_allocate_nothing() {
    let (i, u, y) = table();
    let guid = CString::new(i.guid()).unwrap();
    unsafe {
        let c = x::instantiate::<Gain>(
            c"g".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(x::setup_experiment::<Gain>(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(x::enter_initialization_mode::<Gain>(c), fmi2OK);
        assert_eq!(x::exit_initialization_mode::<Gain>(c), fmi2OK);
        // warm up once (the panic hook is installed lazily)
        x::do_step::<Gain>(c, 0.0, 1e-3, 1);
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        let mut out = 0.0;
        for k in 1..1000 {
            let t = k as f64 * 1e-3;
            assert_eq!(x::set_real::<Gain>(c, &u.vr, 1, &t), fmi2OK);
            assert_eq!(x::do_step::<Gain>(c, t, 1e-3, 1), fmi2OK);
            assert_eq!(x::get_real::<Gain>(c, &y.vr, 1, &mut out), fmi2OK);
        }
        let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
        assert_eq!(out, 2.0 * 0.999);
        assert_eq!(during, 0, "allocations in 999 set/step/get cycles");
        x::free_instance::<Gain>(c);
    }
}
