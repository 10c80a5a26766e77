//! Process-global checks of the Ipopt binding, alone in this test binary on purpose: the test
//! changes the working directory and redirects the process's stdout/stderr file descriptors,
//! which would disturb any test running in parallel in the same process. This binary holds
//! exactly one test, so nothing else runs while it does.
//!
//! It checks that (1) an `ipopt.opt` with `max_iter 0` in the working directory does not
//! change a run (the binding points `option_file_name` elsewhere), and (2) nothing is written
//! to stdout or stderr by Ipopt — not even its once-per-process banner, which is why this is
//! the first Ipopt call of the process. As a control, a run that names the hostile file
//! explicitly does hit `max_iter 0`, so the file would have taken effect. Last, a rejected
//! option is reported as `InvalidOption` without solving; Ipopt prints one line for it.
#![cfg(feature = "ipopt")]

#[path = "it/common/mod.rs"]
mod common;

use common::hs071::{Hs071, F_STAR, START};
use planners::ipopt::{solve, HessianMode, OptionValue, Options, Status};
use std::ffi::{c_char, c_int, c_void};

unsafe extern "C" {
    fn dup(fd: c_int) -> c_int;
    fn dup2(from: c_int, to: c_int) -> c_int;
    fn open(path: *const c_char, flags: c_int, mode: c_int) -> c_int;
    fn close(fd: c_int) -> c_int;
    fn fflush(stream: *mut c_void) -> c_int;
}

const O_WRONLY: c_int = 0o1;
const O_CREAT: c_int = 0o100;
const O_TRUNC: c_int = 0o1000;

/// Runs `f` with fds 1 and 2 redirected to `path`; returns what was written there.
fn captured(path: &std::path::Path, f: impl FnOnce()) -> String {
    let c = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    // SAFETY: plain POSIX calls on valid fds and a NUL-terminated path; the saved fds are
    // restored before returning, and C stdio is flushed on both sides of the redirection.
    unsafe {
        fflush(std::ptr::null_mut());
        let fd = open(c.as_ptr(), O_WRONLY | O_CREAT | O_TRUNC, 0o644);
        assert!(fd >= 0);
        let (out, err) = (dup(1), dup(2));
        dup2(fd, 1);
        dup2(fd, 2);
        f();
        fflush(std::ptr::null_mut());
        dup2(out, 1);
        dup2(err, 2);
        close(out);
        close(err);
        close(fd);
    }
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn a_hostile_ipopt_opt_in_the_cwd_is_ignored_and_nothing_is_printed() {
    let dir = std::env::temp_dir().join(format!("swarmbench-ipopt-isolation-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("ipopt.opt"), "max_iter 0\nprint_level 12\n").unwrap();
    let old_cwd = std::env::current_dir().unwrap();
    std::env::set_current_dir(&dir).unwrap();

    let mut results = Vec::new();
    let out = captured(&dir.join("captured.txt"), || {
        for hessian in [HessianMode::Exact, HessianMode::LimitedMemory] {
            let mut x = START;
            let sol = solve(&mut Hs071::default(), &mut x, None, &Options { hessian, ..Options::default() });
            results.push((sol.status, sol.objective));
        }
    });
    // The control: naming the hostile file makes it bite (and it prints; captured too).
    let mut control = None;
    let _ = captured(&dir.join("control.txt"), || {
        let mut x = START;
        let opts = Options { extra: vec![("option_file_name".into(), OptionValue::Str("ipopt.opt".into()))], ..Options::default() };
        control = Some(solve(&mut Hs071::default(), &mut x, None, &opts).status);
    });

    let mut rejected = None;
    let said = captured(&dir.join("rejected.txt"), || {
        let mut x = START;
        let opts = Options { extra: vec![("no_such_option".into(), OptionValue::Int(1))], ..Options::default() };
        rejected = Some((solve(&mut Hs071::default(), &mut x, None, &opts).status, x));
    });

    std::env::set_current_dir(old_cwd).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(out, "", "Ipopt wrote to stdout/stderr");
    for (status, f) in results {
        assert_eq!(status, Status::SolveSucceeded);
        assert!((f - F_STAR).abs() < 1e-6);
    }
    assert_eq!(control, Some(Status::MaximumIterationsExceeded), "the control should read the file");
    assert_eq!(rejected, Some((Status::InvalidOption, START)));
    assert!(said.contains("no_such_option") && said.lines().filter(|l| !l.trim().is_empty()).count() == 1, "{said}");
}
