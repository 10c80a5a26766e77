//! The safe side of the binding: a general NLP as a trait, and [`solve`].
//!
//!   min f(x)  subject to  x_L ≤ x ≤ x_U,  g_L ≤ g(x) ≤ g_U,
//!
//! with n variables and m constraints; a bound at or beyond ±[`INF`] is absent. The Jacobian
//! of g and the Hessian of the Lagrangian σ_f·∇²f + Σ λ_c ∇²g_c are sparse: the problem states
//! their structure once (as (row, column) pairs, the Hessian's lower triangle only) and fills
//! the values in that order.
//!
//! Callbacks run inside `std::panic::catch_unwind`: a panic is never unwound across the C
//! frames; it makes the callback return false to Ipopt, the solve is stopped at the next
//! iteration and reported as [`Status::CallbackPanicked`].
//!
//! One solve at a time per process: Debian's Ipopt uses the sequential MUMPS, whose global
//! state is not thread-safe (two concurrent solves crashed with `PB allocation in
//! DMUMPS_LOAD_INIT` and SIGSEGV in the tests), so [`solve`] holds a process-wide lock from
//! problem creation to its release. Solves from several threads are serialized; the wait is
//! booked with `timing::excluding_wait`, so the harness's compute-time boundaries leave it out
//! (wall-time columns keep it).

use super::ffi;
use super::options::{HessianMode, OptionValue, Options, NO_OPTION_FILE, WARM_START};
use super::status::Status;
use std::ffi::{c_int, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Serializes all use of Ipopt in the process (see the module doc).
static IPOPT_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Ipopt's infinity: bounds at or beyond ±1e19 are absent (`nlp_lower/upper_bound_inf`).
pub const INF: f64 = 1e19;

/// A nonlinear program for Ipopt. Evaluations return false (or `None`) when they cannot
/// evaluate at x; Ipopt then shortens its step.
pub trait Nlp {
    fn num_vars(&self) -> usize;
    fn num_constraints(&self) -> usize {
        0
    }
    fn var_bounds(&self, lower: &mut [f64], upper: &mut [f64]);
    fn constraint_bounds(&self, _lower: &mut [f64], _upper: &mut [f64]) {}
    fn objective(&mut self, x: &[f64]) -> Option<f64>;
    fn gradient(&mut self, x: &[f64], grad: &mut [f64]) -> bool;
    fn constraints(&mut self, _x: &[f64], _g: &mut [f64]) -> bool {
        true
    }
    /// Nonzeros of ∂g/∂x as (constraint, variable).
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        Vec::new()
    }
    /// Values of ∂g/∂x in the order of [`Nlp::jacobian_structure`].
    fn jacobian_values(&mut self, _x: &[f64], _values: &mut [f64]) -> bool {
        true
    }
    /// Lower-triangle nonzeros (row ≥ column) of the Hessian of the Lagrangian, or `None` if
    /// the problem has no exact Hessian (then only [`HessianMode::LimitedMemory`] works).
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        None
    }
    /// σ_f·∇²f + Σ_c λ_c ∇²g_c in the order of [`Nlp::hessian_structure`].
    fn hessian_values(&mut self, _x: &[f64], _obj_factor: f64, _lambda: &[f64], _values: &mut [f64]) -> bool {
        false
    }
}

/// Multipliers of the constraints and of the lower and upper variable bounds.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Multipliers {
    pub g: Vec<f64>,
    pub x_l: Vec<f64>,
    pub x_u: Vec<f64>,
}

/// The result of [`solve`]; x is written in place.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub status: Status,
    /// f at the returned x (NaN if Ipopt did not iterate).
    pub objective: f64,
    /// Ipopt's last iteration count.
    pub iterations: u32,
    /// Calls of the objective and gradient callbacks.
    pub evaluations: u32,
    /// g at the returned x.
    pub g: Vec<f64>,
    pub multipliers: Multipliers,
}

/// What the callbacks see through `user_data`.
struct Context<'a> {
    nlp: &'a mut dyn Nlp,
    n: usize,
    m: usize,
    jac: Vec<(usize, usize)>,
    hess: Vec<(usize, usize)>,
    panicked: bool,
    iterations: u32,
    evaluations: u32,
}

impl Context<'_> {
    /// Runs `f` on the context behind `user_data`, catching panics; false on panic.
    ///
    /// SAFETY (for callers): `user_data` must be the `*mut Context` passed to `IpoptSolve` by
    /// [`solve`], which outlives the solve and is accessed by nothing else meanwhile (Ipopt
    /// calls the callbacks one at a time on the solving thread).
    unsafe fn with(user_data: ffi::UserDataPtr, f: impl FnOnce(&mut Context<'_>) -> bool) -> ffi::Bool {
        // SAFETY: see the function's contract.
        let ctx = unsafe { &mut *(user_data as *mut Context<'_>) };
        if ctx.panicked {
            return 0;
        }
        match catch_unwind(AssertUnwindSafe(|| f(ctx))) {
            Ok(ok) => ok as ffi::Bool,
            Err(_) => {
                ctx.panicked = true;
                0
            }
        }
    }
}

/// Builds a slice from Ipopt's pointer, empty if the pointer is null or the length is zero.
///
/// SAFETY (for callers): a non-null `p` must point to `len` valid values for the lifetime.
unsafe fn slice<'a, T>(p: *const T, len: usize) -> &'a [T] {
    if p.is_null() || len == 0 {
        &[]
    } else {
        // SAFETY: see the function's contract.
        unsafe { std::slice::from_raw_parts(p, len) }
    }
}

/// The mutable twin of [`slice`].
///
/// SAFETY (for callers): as [`slice`], and nothing else may access the values meanwhile.
unsafe fn slice_mut<'a, T>(p: *mut T, len: usize) -> &'a mut [T] {
    if p.is_null() || len == 0 {
        &mut []
    } else {
        // SAFETY: see the function's contract.
        unsafe { std::slice::from_raw_parts_mut(p, len) }
    }
}

// SAFETY (all callbacks below): Ipopt passes `x` with n values, output arrays with the sizes
// stated in the header (n for the gradient, m for g, nele_* for structure and values,
// m for lambda), and the `user_data` given to `IpoptSolve`, which is our `Context`.

extern "C" fn eval_f(n: ffi::Index, x: *mut f64, _new_x: ffi::Bool, obj: *mut f64, ud: ffi::UserDataPtr) -> ffi::Bool {
    // SAFETY: see above.
    unsafe {
        Context::with(ud, |c| {
            c.evaluations += 1;
            match c.nlp.objective(slice(x, n as usize)) {
                Some(f) => {
                    *obj = f;
                    true
                }
                None => false,
            }
        })
    }
}

extern "C" fn eval_grad_f(n: ffi::Index, x: *mut f64, _new_x: ffi::Bool, grad: *mut f64, ud: ffi::UserDataPtr) -> ffi::Bool {
    // SAFETY: see above.
    unsafe {
        Context::with(ud, |c| {
            c.evaluations += 1;
            c.nlp.gradient(slice(x, n as usize), slice_mut(grad, n as usize))
        })
    }
}

extern "C" fn eval_g(n: ffi::Index, x: *mut f64, _new_x: ffi::Bool, m: ffi::Index, g: *mut f64, ud: ffi::UserDataPtr) -> ffi::Bool {
    // SAFETY: see above.
    unsafe { Context::with(ud, |c| m == 0 || c.nlp.constraints(slice(x, n as usize), slice_mut(g, m as usize))) }
}

extern "C" fn eval_jac_g(
    n: ffi::Index,
    x: *mut f64,
    _new_x: ffi::Bool,
    _m: ffi::Index,
    nele: ffi::Index,
    rows: *mut ffi::Index,
    cols: *mut ffi::Index,
    values: *mut f64,
    ud: ffi::UserDataPtr,
) -> ffi::Bool {
    // SAFETY: see above; with `values` null Ipopt asks for the structure in rows/cols.
    unsafe {
        Context::with(ud, |c| {
            let nele = nele as usize;
            if nele != c.jac.len() {
                return false;
            }
            if values.is_null() {
                fill_structure(&c.jac, slice_mut(rows, nele), slice_mut(cols, nele));
                true
            } else {
                c.nlp.jacobian_values(slice(x, n as usize), slice_mut(values, nele))
            }
        })
    }
}

extern "C" fn eval_h(
    n: ffi::Index,
    x: *mut f64,
    _new_x: ffi::Bool,
    obj_factor: f64,
    m: ffi::Index,
    lambda: *mut f64,
    _new_lambda: ffi::Bool,
    nele: ffi::Index,
    rows: *mut ffi::Index,
    cols: *mut ffi::Index,
    values: *mut f64,
    ud: ffi::UserDataPtr,
) -> ffi::Bool {
    // SAFETY: see above; with `values` null Ipopt asks for the structure in rows/cols.
    unsafe {
        Context::with(ud, |c| {
            let nele = nele as usize;
            if nele != c.hess.len() {
                return false;
            }
            if values.is_null() {
                fill_structure(&c.hess, slice_mut(rows, nele), slice_mut(cols, nele));
                true
            } else {
                let lambda = slice(lambda, m as usize);
                c.nlp.hessian_values(slice(x, n as usize), obj_factor, lambda, slice_mut(values, nele))
            }
        })
    }
}

#[allow(clippy::too_many_arguments)]
extern "C" fn intermediate(
    _alg_mod: ffi::Index,
    iter_count: ffi::Index,
    _obj: f64,
    _inf_pr: f64,
    _inf_du: f64,
    _mu: f64,
    _d_norm: f64,
    _reg: f64,
    _alpha_du: f64,
    _alpha_pr: f64,
    _ls: ffi::Index,
    ud: ffi::UserDataPtr,
) -> ffi::Bool {
    // SAFETY: see above. Returning false (after a caught panic) asks Ipopt to stop.
    unsafe {
        Context::with(ud, |c| {
            c.iterations = iter_count.max(0) as u32;
            true
        })
    }
}

fn fill_structure(s: &[(usize, usize)], rows: &mut [ffi::Index], cols: &mut [ffi::Index]) {
    for (k, &(r, c)) in s.iter().enumerate() {
        rows[k] = r as ffi::Index;
        cols[k] = c as ffi::Index;
    }
}

/// Finite bounds as given, absent ones (±∞ or beyond ±[`INF`]) as Ipopt's ±2e19.
fn ipopt_bound(b: f64) -> f64 {
    if b >= INF {
        2e19
    } else if b <= -INF {
        -2e19
    } else {
        b
    }
}

/// Frees the problem however [`solve`] returns.
struct Handle(ffi::IpoptProblem);

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: the pointer came from CreateIpoptProblem, is non-null and freed once here.
        unsafe { ffi::FreeIpoptProblem(self.0) }
    }
}

impl Handle {
    /// Sets one option; false if Ipopt rejects it (or the keyword holds a NUL byte).
    fn set(&self, key: &str, value: &OptionValue) -> bool {
        let Ok(k) = CString::new(key) else { return false };
        // SAFETY: the problem pointer is live; Ipopt copies the NUL-terminated strings and
        // does not write through the (non-const in the header) pointers.
        unsafe {
            match value {
                OptionValue::Str(s) => match CString::new(s.as_str()) {
                    Ok(v) => ffi::AddIpoptStrOption(self.0, k.as_ptr() as *mut _, v.as_ptr() as *mut _) != 0,
                    Err(_) => false,
                },
                OptionValue::Num(x) => ffi::AddIpoptNumOption(self.0, k.as_ptr() as *mut _, *x) != 0,
                OptionValue::Int(i) => ffi::AddIpoptIntOption(self.0, k.as_ptr() as *mut _, *i) != 0,
            }
        }
    }
}

fn failed(status: Status, n: usize, m: usize) -> Solution {
    Solution {
        status,
        objective: f64::NAN,
        iterations: 0,
        evaluations: 0,
        g: vec![f64::NAN; m],
        multipliers: Multipliers { g: vec![0.0; m], x_l: vec![0.0; n], x_u: vec![0.0; n] },
    }
}

/// The options every solve sets, then the caller's.
fn option_list(opts: &Options, warm: bool) -> Vec<(String, OptionValue)> {
    let s = |k: &str, v: &str| (k.to_string(), OptionValue::Str(v.to_string()));
    let mut list = vec![
        ("print_level".to_string(), OptionValue::Int(0)),
        s("sb", "yes"),
        s("option_file_name", NO_OPTION_FILE),
        ("tol".to_string(), OptionValue::Num(opts.tol)),
        ("max_iter".to_string(), OptionValue::Int(opts.max_iter)),
        s(
            "hessian_approximation",
            match opts.hessian {
                HessianMode::Exact => "exact",
                HessianMode::LimitedMemory => "limited-memory",
            },
        ),
    ];
    if warm {
        list.push(s("warm_start_init_point", "yes"));
        list.extend(WARM_START.iter().map(|&(k, v)| (k.to_string(), OptionValue::Num(v))));
    }
    list.extend(opts.extra.iter().cloned());
    list
}

/// Minimises `nlp` from `x` (written in place with the result). With `warm` the solve is
/// warm-started from these multipliers (sizes m, n, n) with the options of
/// [`super::options::WARM_START`]. Never panics on the problem's account: inconsistent sizes
/// give [`Status::BadProblem`], a rejected option [`Status::InvalidOption`] (Ipopt 3.11 then
/// prints one line on stdout, "Tried to set Option: …", before `print_level` takes effect;
/// the options this module sets itself are all valid, so only a bad [`Options::extra`] can).
pub fn solve(nlp: &mut dyn Nlp, x: &mut [f64], warm: Option<&Multipliers>, opts: &Options) -> Solution {
    let (n, m) = (nlp.num_vars(), nlp.num_constraints());
    if n == 0 || x.len() != n || n > c_int::MAX as usize || m > c_int::MAX as usize {
        return failed(Status::BadProblem, n, m);
    }
    if let Some(w) = warm
        && (w.g.len() != m || w.x_l.len() != n || w.x_u.len() != n)
    {
        return failed(Status::BadProblem, n, m);
    }
    let jac = nlp.jacobian_structure();
    let hess = match (opts.hessian, nlp.hessian_structure()) {
        (HessianMode::Exact, None) => return failed(Status::BadProblem, n, m),
        (HessianMode::Exact, Some(h)) => h,
        (HessianMode::LimitedMemory, _) => Vec::new(),
    };
    if jac.iter().any(|&(r, c)| r >= m || c >= n) || hess.iter().any(|&(r, c)| r >= n || c > r) {
        return failed(Status::BadProblem, n, m);
    }
    let (mut xl, mut xu) = (vec![0.0; n], vec![0.0; n]);
    nlp.var_bounds(&mut xl, &mut xu);
    // Length ≥ 1 so that no pointer handed to Ipopt is dangling, even for m = 0.
    let (mut gl, mut gu) = (vec![0.0; m.max(1)], vec![0.0; m.max(1)]);
    nlp.constraint_bounds(&mut gl[..m], &mut gu[..m]);
    for b in xl.iter_mut().chain(xu.iter_mut()).chain(gl.iter_mut()).chain(gu.iter_mut()) {
        *b = ipopt_bound(*b);
    }
    // A poisoned lock only means another solve's Rust code panicked; Ipopt is not affected.
    // The wait is booked as not compute time (`timing::excluding_wait`): another run's solve.
    let _guard = crate::timing::excluding_wait(|| IPOPT_LOCK.lock().unwrap_or_else(|e| e.into_inner()));
    // SAFETY: the arrays hold n and m values as declared (Ipopt copies them); the callbacks
    // have the header's signatures; index_style 0 = C indexing, as our structures.
    let raw = unsafe {
        ffi::CreateIpoptProblem(
            n as c_int,
            xl.as_mut_ptr(),
            xu.as_mut_ptr(),
            m as c_int,
            gl.as_mut_ptr(),
            gu.as_mut_ptr(),
            jac.len() as c_int,
            hess.len() as c_int,
            0,
            eval_f,
            eval_g,
            eval_grad_f,
            eval_jac_g,
            eval_h,
        )
    };
    if raw.is_null() {
        return failed(Status::InvalidProblemDefinition, n, m);
    }
    let handle = Handle(raw);
    for (k, v) in option_list(opts, warm.is_some()) {
        if !handle.set(&k, &v) {
            return failed(Status::InvalidOption, n, m);
        }
    }
    // SAFETY: the problem is live.
    unsafe { ffi::SetIntermediateCallback(handle.0, intermediate) };
    let mut g = vec![0.0; m.max(1)];
    let mut mult = match warm {
        Some(w) => Multipliers { g: w.g.clone(), x_l: w.x_l.clone(), x_u: w.x_u.clone() },
        None => Multipliers { g: vec![0.0; m], x_l: vec![0.0; n], x_u: vec![0.0; n] },
    };
    mult.g.resize(m.max(1), 0.0);
    let mut objective = f64::NAN;
    let mut ctx = Context { nlp, n, m, jac, hess, panicked: false, iterations: 0, evaluations: 0 };
    // SAFETY: x, mult.x_l, mult.x_u hold n values, g and mult.g at least m; `ctx` outlives
    // the call and is reached only through the callbacks, one at a time.
    let code = unsafe {
        ffi::IpoptSolve(
            handle.0,
            x.as_mut_ptr(),
            g.as_mut_ptr(),
            &mut objective,
            mult.g.as_mut_ptr(),
            mult.x_l.as_mut_ptr(),
            mult.x_u.as_mut_ptr(),
            &mut ctx as *mut Context<'_> as ffi::UserDataPtr,
        )
    };
    drop(handle);
    let status = if ctx.panicked { Status::CallbackPanicked } else { Status::from_code(code) };
    debug_assert!(ctx.n == n && ctx.m == m);
    g.truncate(m);
    mult.g.truncate(m);
    Solution { status, objective, iterations: ctx.iterations, evaluations: ctx.evaluations, g, multipliers: mult }
}
