fn main() {
    // First, before any thread starts: the stop signals are blocked in every thread and taken
    // by one (harness::signals).
    if let Err(e) = harness::signals::install() {
        eprintln!("swarmbench: cannot install the signal handling: {e}");
        std::process::exit(1);
    }
    std::process::exit(harness::cli::main());
}
