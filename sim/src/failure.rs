//! Why the simulator stopped early, and the exit code that says so.

use std::fmt;

/// A one-line reason to stop, and the process exit code.
#[derive(Debug, PartialEq, Eq)]
pub struct Failure {
    /// 2 for a bad request (flag, value, size the core refuses), 1 for
    /// everything else (no display, a file that cannot be written).
    pub code: u8,
    message: String,
}

impl Failure {
    /// The user asked for something that cannot be done: exit 2, like a
    /// clap usage error.
    pub fn usage(message: impl Into<String>) -> Self {
        Self::new(2, message)
    }

    /// The request was fine but the environment failed it: exit 1.
    pub fn runtime(message: impl Into<String>) -> Self {
        Self::new(1, message)
    }

    fn new(code: u8, message: impl Into<String>) -> Self {
        // One line on stderr, whatever a library put in its message.
        let message = message
            .into()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        Self { code, message }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        out.write_str(&self.message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_one_line() {
        let failure = Failure::runtime("first\nsecond  third\n");
        assert_eq!(failure.to_string(), "first second third");
        assert_eq!(failure.code, 1);
        assert_eq!(Failure::usage("x").code, 2);
    }
}
