//! The scenario reader on arbitrary text, then its validation against a small model and input
//! lookups at the scenario's own times: all must end in a value or an `ImportError`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sinew::OdeModel;

/// Two states, one input, one parameter, one output.
const MODEL: &str = r#"{"format": "sympy-ode/1", "name": "fuzz", "time": "Symbol('t')",
 "states": ["Function('q')(Symbol('t'))", "Function('u')(Symbol('t'))"],
 "inputs": ["Function('e')(Symbol('t'))"], "parameters": ["Symbol('k')"],
 "mass_matrix": [["Integer(1)", "Integer(0)"], ["Integer(0)", "Integer(1)"]],
 "forcing": ["Function('u')(Symbol('t'))",
   "Add(Mul(Integer(-1), Symbol('k'), Function('q')(Symbol('t'))), Function('e')(Symbol('t')))"],
 "parameter_values": [2.0], "initial_state": [0.1, 0.0],
 "outputs": {"spring": "Mul(Symbol('k'), Function('q')(Symbol('t')))"}}"#;

fn model() -> OdeModel {
    sinew::import::parse_model(MODEL).expect("the fuzz model is valid")
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(sc) = sinew::import::parse_scenario(text) else {
        return;
    };
    if sc.validate(&model(), "scenario").is_ok()
        && let Some(s) = &sc.input_schedule
    {
        for t in sc.t_eval.iter().flatten().chain(&s.breaks) {
            let _ = s.value_at(*t);
        }
    }
});
