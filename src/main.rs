//! The `hopper` command line: parses, calls the library, prints.

mod cli;

fn main() -> std::process::ExitCode {
    restore_sigpipe();
    cli::main()
}

/// Rust starts programs with SIGPIPE ignored, so that printing into a closed pipe
/// (`hopper solve all | head -1`) makes `println!` panic. A command-line tool should end
/// quietly there, as `cat` does: restore the default disposition.
#[cfg(unix)]
fn restore_sigpipe() {
    unsafe extern "C" {
        fn signal(signum: i32, handler: usize) -> usize;
    }
    const SIGPIPE: i32 = 13;
    const SIG_DFL: usize = 0;
    // SAFETY: `signal` from the C library with a valid signal number and the default
    // handler; called once, before any other thread exists.
    unsafe {
        signal(SIGPIPE, SIG_DFL);
    }
}

#[cfg(not(unix))]
fn restore_sigpipe() {}
