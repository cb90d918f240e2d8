//! `samara`: the command-line program (all of it is in the `samara_cli`
//! library, `lib.rs`, so that a test can declare a command of its own).

use std::process::ExitCode;

fn main() -> ExitCode {
    // Exit quietly when the reader of our output goes away (`samara … | head`),
    // as command-line tools do, instead of failing on the broken pipe.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any
    // thread is started has no other effect.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    samara_cli::main()
}
