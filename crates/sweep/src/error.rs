//! The one error type of the crate: every way a spec, a command line, a shard file or a sweep can
//! go wrong, each naming the offending key, run or file.

/// Everything that can be wrong with a spec, a command line, a shard file or a sweep.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The spec is not valid JSON, or a value has the wrong type (serde's message, with line and
    /// column).
    #[error("spec: {message}")]
    Parse {
        /// What the JSON reader said.
        message: String,
    },
    /// A key the spec format does not have (a misspelt key would otherwise be dropped silently).
    #[error("spec: {at}: unknown key `{key}` (did you mean `{nearest}`?)")]
    UnknownKey {
        /// Where the key sits: `top level`, `parameters[1]`, `design`, …
        at: String,
        /// The key given.
        key: String,
        /// The valid key nearest to it (edit distance).
        nearest: String,
    },
    /// A field of the spec has an unusable value.
    #[error("spec: {field}: {message}")]
    Invalid {
        /// The offending field (`parameters[1].high`, `design.n`, …).
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// A name in the spec that the model does not have.
    #[error("spec: {field}: unknown {kind} `{name}` (the model has: {known})")]
    UnknownName {
        /// The field holding the name.
        field: String,
        /// `parameter`, `state`, `output`, `input` or `metric kind`.
        kind: &'static str,
        /// The name given.
        name: String,
        /// The names available, comma-separated.
        known: String,
    },
    /// A run's initial state violates a constraint of the model and the spec did not ask for it
    /// to be made consistent. Raised before the first run starts.
    #[error(
        "initial state of run {run} violates {what} constraint {index}: residual {residual:e} exceeds the tolerance {tolerance:e}; set \"make_consistent\": true in the spec to solve the dependent coordinates and speeds"
    )]
    Inconsistent {
        /// The first run (in run order) found violating it.
        run: usize,
        /// `holonomic` or `velocity`.
        what: &'static str,
        /// The constraint's index in its level.
        index: usize,
        /// The constraint's value at the initial state.
        residual: f64,
        /// The largest residual accepted (`constraint_tolerance`).
        tolerance: f64,
    },
    /// A run selection (`--runs`, or the runs given to a sweep) that names no run or a run the
    /// design does not have.
    #[error("run selection: {message}")]
    Runs {
        /// What is wrong.
        message: String,
    },
    /// A bad command line.
    #[error("command line: {message}")]
    Usage {
        /// What is wrong, with the usage text.
        message: String,
    },
    /// Every run of the sweep failed (the rows, each with its message, were still written).
    #[error("all {total} runs failed; the first, run {run}: {message}")]
    AllFailed {
        /// Runs made.
        total: usize,
        /// The first failed run.
        run: usize,
        /// Its failure message.
        message: String,
    },
    /// The stop flag (Ctrl-C) stopped the sweep; the finished rows were written.
    #[error(
        "interrupted: {done} of {total} runs done and written to {out}; `--resume {out}` runs the {missing} others"
    )]
    Interrupted {
        /// Runs finished and written.
        done: usize,
        /// Runs asked for.
        total: usize,
        /// Runs not made.
        missing: usize,
        /// Where the rows went.
        out: String,
    },
    /// Runs missing from shard files being merged (all of them listed, as ranges).
    #[error("merge: {count} of {total} runs missing: {runs}")]
    MissingRuns {
        /// How many are missing.
        count: usize,
        /// Runs expected.
        total: usize,
        /// The missing run indices, as ranges (`4, 9, 14-19`).
        runs: String,
    },
    /// A CSV file (a shard or a sweep to resume) that cannot be used.
    #[error("{file}: {message}")]
    Csv {
        /// The file (or `shards` for problems across files).
        file: String,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Building or compiling the model failed.
    #[error("model: {0}")]
    Model(#[from] sinew::Error),
}

impl SweepError {
    /// The exit status a command line gives this error: 1 when runs were made but the sweep did
    /// not succeed (every run failed, or it was interrupted), 2 for bad input (everything else).
    pub fn exit_code(&self) -> u8 {
        match self {
            SweepError::AllFailed { .. } | SweepError::Interrupted { .. } => 1,
            _ => 2,
        }
    }
}

/// An [`SweepError::Invalid`].
pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> SweepError {
    SweepError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// `names` comma-separated, or `none`.
pub(crate) fn known(names: &[String]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}
