//! The `tirelab` binary: with no arguments the native app; with a subcommand the command line; on
//! wasm32 the web app.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    #[cfg(feature = "app")]
    if std::env::args_os().len() <= 1 {
        return tirelab::app::native::run();
    }
    #[cfg(feature = "cli")]
    {
        tirelab::cli::main_with(std::env::args_os())
    }
    #[cfg(not(feature = "cli"))]
    {
        eprintln!("tirelab was built without its command line (feature `cli`)");
        std::process::ExitCode::from(2)
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {
    tirelab::app::web::start();
}
