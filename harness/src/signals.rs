//! Stopping on SIGINT, SIGTERM and SIGHUP: the running external planners (their whole process
//! groups) are killed, uncommitted staging folders are removed — after waiting for a swap in
//! progress to finish, so the results folder stays old or new — and the process exits with
//! 128 + the signal's number (130, 143, 129), as a shell reports a process the signal ended.
//!
//! The signals are blocked in every thread (the mask is inherited by threads started later, so
//! [`install`] must run first thing in `main`) and one thread takes them with `sigwait`: the
//! clean-up then runs as ordinary code, not in a signal handler. Planner programs get the
//! default mask back before they start (`sim::external::process`).

const SIGNALS: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

fn signal_set() -> libc::sigset_t {
    // SAFETY: sigemptyset/sigaddset initialise and fill a local set.
    unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        for s in SIGNALS {
            libc::sigaddset(&mut set, s);
        }
        set
    }
}

/// Blocks the stop signals and starts the thread that handles them.
pub fn install() -> std::io::Result<()> {
    let set = signal_set();
    // SAFETY: changes this thread's signal mask; `set` is initialised.
    let rc = unsafe { libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) };
    if rc != 0 {
        return Err(std::io::Error::from_raw_os_error(rc));
    }
    std::thread::Builder::new().name("signals".into()).spawn(move || loop {
        let mut sig: libc::c_int = 0;
        // SAFETY: waits for one of the blocked signals in `set`.
        if unsafe { libc::sigwait(&set, &mut sig) } == 0 {
            stop(sig);
        }
    })?;
    Ok(())
}

fn stop(sig: libc::c_int) -> ! {
    let name = match sig {
        libc::SIGINT => "SIGINT",
        libc::SIGTERM => "SIGTERM",
        _ => "SIGHUP",
    };
    let _ = std::io::Write::write_all(
        &mut std::io::stderr(),
        format!("swarmbench: {name}: stopping the external planners and removing the staging folders\n").as_bytes(),
    );
    sim::external::process::kill_all();
    crate::results::open_staging::abandon_all();
    // SAFETY: _exit ends the process without running destructors or atexit handlers while
    // other threads may still be running.
    unsafe { libc::_exit(128 + sig) }
}
