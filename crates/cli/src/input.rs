//! Reading what the commands are given: a model (a file or `@tutorial`) and a scenario.

use std::path::Path;
use std::time::Instant;

use sinew::OdeModel;
use sinew::Scenario;
use sinew::import::{load_model, load_scenario};

use crate::fail::{Fail, bad};

/// The model argument naming the built-in tutorial model instead of a file.
pub const TUTORIAL: &str = "@tutorial";

/// The model of a `MODEL` argument (a file, or [`TUTORIAL`]: the tutorial's arm-and-lever model
/// derived natively) and the seconds it took to read or derive.
pub fn load(path: &Path) -> Result<(OdeModel, f64), Fail> {
    let start = Instant::now();
    let model = if path == Path::new(TUTORIAL) {
        // The tutorial's initial guess made consistent, as the tutorial does with `fsolve`.
        let mut m = sinew::tutorial::arm_lever()?.0;
        let x0 = sinew::consistent_state(
            &m,
            &m.initial_state,
            &m.parameter_values,
            sinew::InitOptions::default(),
        )
        .map_err(sinew::Error::from)?;
        m.initial_state = x0;
        m
    } else {
        load_model(path)?
    };
    Ok((model, start.elapsed().as_secs_f64()))
}

/// The scenario file, or the empty scenario.
pub fn scenario(path: Option<&Path>) -> Result<Scenario, Fail> {
    Ok(match path {
        Some(p) => load_scenario(p)?,
        None => Scenario::default(),
    })
}

/// Reads a JSON file of any shape, with the readers' error reports (line and column, a bare
/// `NaN` named), floats correctly rounded.
pub fn json_file(path: &Path) -> Result<serde_json::Value, Fail> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad(format!("cannot read {}: {e}", path.display())))?;
    sinew::import::parse_json(&text).map_err(|e| bad(format!("{}: {e}", path.display())))
}

/// Writes `text` and a newline to `out`, or to stdout for `-`.
pub fn write_text(out: &str, text: &str) -> Result<(), Fail> {
    use std::io::Write;
    if out == "-" {
        let mut s = std::io::stdout().lock();
        writeln!(s, "{text}").map_err(|e| bad(format!("cannot write stdout: {e}")))
    } else {
        std::fs::write(out, format!("{text}\n"))
            .map_err(|e| bad(format!("cannot write {out}: {e}")))
    }
}
