//! The message of a failed integration, with the origin of a non-finite value appended: one
//! function, [`integration_failure`], so that the facade's typed failure can be read in one place.

use sinew::Scenario;
use sinew::{CompiledModel, OdeModel, SimOptions};

/// `message` of a failed integration (the facade's: what stopped the run, the last accepted time
/// and state, then earlier diagnostics marked as such), followed, when the failure was a
/// non-finite derivative, by its origin ([`sinew::explain_failure`]: the operation, its
/// arguments, the equation and the time). The facade reports the failure as text, so its kind is
/// recognised by the integrator's wording `non-finite`; the diagnosis repeats the integration,
/// which a non-finite failure has cut short.
pub fn integration_failure(
    model: &OdeModel,
    compiled: &CompiledModel,
    sc: &Scenario,
    opts: &SimOptions,
    message: String,
) -> String {
    if !message.contains("non-finite") {
        return message;
    }
    match sinew::explain_failure(model, compiled, sc, opts) {
        Ok(Some(d)) => format!("{message}; cause: {d}"),
        Ok(None) => format!("{message}; cause: no operation of M or F is non-finite there"),
        Err(e) => format!("{message}; no diagnosis: {e}"),
    }
}
