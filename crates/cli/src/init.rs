//! `sinew init`: an initial state consistent with the constraints.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;
use sinew::{Error, InitOptions, consistent_state};

use crate::fail::Fail;
use crate::input::{load, scenario, write_text};

/// `sinew init`.
#[derive(Args, Debug)]
#[command(after_help = "Example:
  sinew init @tutorial
  sinew init model.json --scenario scenario.json")]
pub struct InitArgs {
    /// The model file, or `@tutorial` for the tutorial model derived natively.
    pub model: PathBuf,
    /// Scenario with initial_state / parameter_values to start from.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

/// Runs `sinew init`.
pub fn run(a: &InitArgs) -> Result<(), Fail> {
    let (model, scen) = (&a.model, a.scenario.as_deref());
    let (model, _) = load(model)?;
    let sc = scenario(scen)?;
    sc.validate(&model.signature()).map_err(Error::from)?;
    let (x0, p) = sc.values(&model.signature()).map_err(Error::from)?;
    let x = consistent_state(&model, &x0, &p, InitOptions::default()).map_err(Error::from)?;
    let text = json!({"state_names": model.state_names, "initial_state": x});
    write_text("-", &text.to_string())
}
