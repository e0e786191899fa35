//! A failed command: its one-line message and exit status (2 bad input, 1 failed integration).

use sinew::Error;

/// A failure of the command: its message and exit status.
pub struct Fail {
    /// The message, printed after `sinew: `.
    pub message: String,
    /// The exit status.
    pub code: u8,
}

impl From<Error> for Fail {
    fn from(e: Error) -> Fail {
        let code = if matches!(e, Error::Integration { .. }) {
            1
        } else {
            2
        };
        Fail {
            message: e.to_string(),
            code,
        }
    }
}

impl From<sinew::import::ImportError> for Fail {
    fn from(e: sinew::import::ImportError) -> Fail {
        Fail::from(Error::from(e))
    }
}

impl From<sinew::output::OutputError> for Fail {
    fn from(e: sinew::output::OutputError) -> Fail {
        bad(e.to_string())
    }
}

impl From<sinew::plot::PlotError> for Fail {
    fn from(e: sinew::plot::PlotError) -> Fail {
        bad(e.to_string())
    }
}

/// Bad input: exit status 2.
pub fn bad(message: impl Into<String>) -> Fail {
    Fail {
        message: message.into(),
        code: 2,
    }
}
