//! The raw C interface of Ipopt 3.11 (`IpStdCInterface.h`), declared by hand.
//!
//! Why by hand: the `ipopt` crate needs bindgen, libclang and the dev package with OpenMPI,
//! and prints `dbg!` lines on every solve (see `shared/DEPENDENCIES.md`). These nine functions
//! are all we need; we link Debian's runtime library `libipopt.so.1` (package
//! `coinor-libipopt1v5`) by its file name, so no headers or `.so` symlink are needed.
//!
//! Types as in the header: `Number = double`, `Index = Int = Bool = int`, `IpoptProblem` an
//! opaque pointer, `UserDataPtr = void*`. Array arguments are `Number*`/`Index*` (not const in
//! 3.11). Nothing outside `crate::ipopt` may use this module.

use std::ffi::{c_char, c_int, c_void};

pub type Number = f64;
pub type Index = c_int;
pub type Int = c_int;
pub type Bool = c_int;
pub type UserDataPtr = *mut c_void;

/// `struct IpoptProblemInfo`, never dereferenced on the Rust side.
#[repr(C)]
pub struct IpoptProblemInfo {
    _private: [u8; 0],
}
pub type IpoptProblem = *mut IpoptProblemInfo;

pub type EvalFCb = extern "C" fn(n: Index, x: *mut Number, new_x: Bool, obj_value: *mut Number, user_data: UserDataPtr) -> Bool;
pub type EvalGradFCb = extern "C" fn(n: Index, x: *mut Number, new_x: Bool, grad_f: *mut Number, user_data: UserDataPtr) -> Bool;
pub type EvalGCb = extern "C" fn(n: Index, x: *mut Number, new_x: Bool, m: Index, g: *mut Number, user_data: UserDataPtr) -> Bool;
pub type EvalJacGCb = extern "C" fn(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    m: Index,
    nele_jac: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: UserDataPtr,
) -> Bool;
pub type EvalHCb = extern "C" fn(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    obj_factor: Number,
    m: Index,
    lambda: *mut Number,
    new_lambda: Bool,
    nele_hess: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: UserDataPtr,
) -> Bool;
pub type IntermediateCb = extern "C" fn(
    alg_mod: Index,
    iter_count: Index,
    obj_value: Number,
    inf_pr: Number,
    inf_du: Number,
    mu: Number,
    d_norm: Number,
    regularization_size: Number,
    alpha_du: Number,
    alpha_pr: Number,
    ls_trials: Index,
    user_data: UserDataPtr,
) -> Bool;

// SAFETY (of the declarations): every signature is copied from IpStdCInterface.h of Ipopt
// 3.11.9 with the type aliases above, which match the header's typedefs on this platform
// (LP64: int is 32 bits = c_int, double = f64). `ApplicationReturnStatus` is a C enum, i.e.
// an `int`; it is received as `c_int` so that an unexpected value is not undefined behaviour.
#[link(name = "libipopt.so.1", kind = "dylib", modifiers = "+verbatim")]
unsafe extern "C" {
    /// Copies the bound arrays; returns NULL on invalid sizes or missing callbacks.
    pub fn CreateIpoptProblem(
        n: Index,
        x_l: *mut Number,
        x_u: *mut Number,
        m: Index,
        g_l: *mut Number,
        g_u: *mut Number,
        nele_jac: Index,
        nele_hess: Index,
        index_style: Index,
        eval_f: EvalFCb,
        eval_g: EvalGCb,
        eval_grad_f: EvalGradFCb,
        eval_jac_g: EvalJacGCb,
        eval_h: EvalHCb,
    ) -> IpoptProblem;
    pub fn FreeIpoptProblem(ipopt_problem: IpoptProblem);
    /// Returns false if Ipopt rejects the option (unknown keyword or invalid value).
    pub fn AddIpoptStrOption(ipopt_problem: IpoptProblem, keyword: *mut c_char, val: *mut c_char) -> Bool;
    pub fn AddIpoptNumOption(ipopt_problem: IpoptProblem, keyword: *mut c_char, val: Number) -> Bool;
    pub fn AddIpoptIntOption(ipopt_problem: IpoptProblem, keyword: *mut c_char, val: Int) -> Bool;
    pub fn SetIntermediateCallback(ipopt_problem: IpoptProblem, intermediate_cb: IntermediateCb) -> Bool;
    /// `x` is the start on entry and the result on exit; `g`, `mult_*` receive the final
    /// constraint values and multipliers (and give the start multipliers on a warm start).
    pub fn IpoptSolve(
        ipopt_problem: IpoptProblem,
        x: *mut Number,
        g: *mut Number,
        obj_val: *mut Number,
        mult_g: *mut Number,
        mult_x_l: *mut Number,
        mult_x_u: *mut Number,
        user_data: UserDataPtr,
    ) -> c_int;
}
