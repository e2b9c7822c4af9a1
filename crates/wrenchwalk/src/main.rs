//! The `wrenchwalk` command-line program; its commands live, private, in the library.

fn main() -> std::process::ExitCode {
    wrenchwalk::run_command_line()
}
