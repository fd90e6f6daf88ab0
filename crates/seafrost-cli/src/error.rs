//! Exit-code convention of the `seafrost` command.
//!
//! * exit 0: success
//! * exit 2: bad input (usage, file contents, parameters out of range); the message says
//!   where and what is wrong
//! * exit 1: runtime failure (no adapter, device lost, I/O)
//!
//! A panic on any user input is a bug.

use std::fmt;

/// An error that knows which exit code it maps to.
pub enum CliError {
    /// Bad input: exit code 2.
    Input(anyhow::Error),
    /// Runtime failure: exit code 1.
    Runtime(anyhow::Error),
}

impl CliError {
    pub fn input(e: impl Into<anyhow::Error>) -> Self {
        CliError::Input(e.into())
    }
    pub fn runtime(e: impl Into<anyhow::Error>) -> Self {
        CliError::Runtime(e.into())
    }
    pub fn input_msg(msg: impl fmt::Display) -> Self {
        CliError::Input(anyhow::anyhow!("{msg}"))
    }
    pub fn runtime_msg(msg: impl fmt::Display) -> Self {
        CliError::Runtime(anyhow::anyhow!("{msg}"))
    }
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) => 2,
            CliError::Runtime(_) => 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = match self {
            CliError::Input(e) | CliError::Runtime(e) => e,
        };
        // The whole chain of causes on one line: "reading x.toml: line 3: ...". Many errors
        // (the image decoders', io's through other crates) already print their cause in
        // their own message and return it from `source()` as well; a cause whose text is
        // already on the line is not repeated.
        let mut line = e.to_string();
        for cause in e.chain().skip(1) {
            let text = cause.to_string();
            if !line.contains(&text) {
                line.push_str(": ");
                line.push_str(&text);
            }
        }
        write!(f, "{line}")
    }
}

pub type CliResult<T = ()> = Result<T, CliError>;
