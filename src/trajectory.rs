//! A simulated trajectory with its outputs, work counters, status and timings, and its writers
//! (the JSON and CSV formats of `sinew simulate`).

use std::io::Write;

use sinew_ode::Stats;

/// Wall-clock seconds spent in each stage.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    /// Reading and building the model.
    pub parse_s: f64,
    /// Lowering and JIT compilation.
    pub compile_s: f64,
    /// Integration.
    pub integrate_s: f64,
}

/// The result of a simulation, complete or partial.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Names of the states, in order.
    pub state_names: Vec<String>,
    /// Sample times.
    pub t: Vec<f64>,
    /// `x[s]` is the state at `t[s]`.
    pub x: Vec<Vec<f64>>,
    /// Named outputs at the sample times.
    pub outputs: Vec<(String, Vec<f64>)>,
    /// Work counters of the integration.
    pub stats: Stats,
    /// `None` when the integration reached the end; the failure message otherwise.
    pub failure: Option<String>,
    /// Stage timings.
    pub timing: Timing,
}

impl Trajectory {
    /// True if the integration reached the end time.
    pub fn is_ok(&self) -> bool {
        self.failure.is_none()
    }

    /// The JSON document of `sinew simulate --out FILE.json`.
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::json;
        let outputs: serde_json::Map<String, serde_json::Value> = self
            .outputs
            .iter()
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect();
        json!({
            "status": if self.is_ok() { "ok" } else { "failed" },
            "message": self.failure,
            "state_names": self.state_names,
            "t": self.t,
            "x": self.x,
            "outputs": outputs,
            "stats": {
                "nfev": self.stats.nfev,
                "njev": self.stats.njev,
                "nlu": self.stats.nlu,
                "naccept": self.stats.naccept,
                "nreject": self.stats.nreject,
            },
            "timing": {
                "parse_s": self.timing.parse_s,
                "compile_s": self.timing.compile_s,
                "integrate_s": self.timing.integrate_s,
            },
        })
    }

    /// CSV: a header `t,<state names>,<output names>` then one row per sample, full precision.
    pub fn write_csv(&self, mut w: impl Write) -> std::io::Result<()> {
        write!(w, "t")?;
        for n in &self.state_names {
            write!(w, ",{n}")?;
        }
        for (n, _) in &self.outputs {
            write!(w, ",{n}")?;
        }
        writeln!(w)?;
        for (s, t) in self.t.iter().enumerate() {
            write!(w, "{t:?}")?;
            for v in &self.x[s] {
                write!(w, ",{v:?}")?;
            }
            for (_, o) in &self.outputs {
                write!(w, ",{:?}", o[s])?;
            }
            writeln!(w)?;
        }
        Ok(())
    }
}
