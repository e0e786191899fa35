//! The options shared by the commands that integrate: the method (one name table, SciPy's names
//! as aliases) and the tolerances (positive, raised to what `f64` can deliver).

use clap::Args;
use sinew::SimOptions;
use sinew::ode::Method;

use crate::fail::{Fail, bad};

/// SciPy's `solve_ivp` names that mean one of Sinew's methods (beyond the names equal up to
/// letter case: `DOP853`, `BDF`).
const SCIPY_ALIASES: &[(&str, Method)] = &[("RK45", Method::Dopri5), ("Radau", Method::Radau5)];

/// Names of other tools' methods Sinew does not have, with what to use instead.
const NOT_HERE: &[(&str, &str)] = &[
    (
        "LSODA",
        "LSODA (automatic stiff/non-stiff switching) is not available: use `dopri5` (SciPy's \
         RK45) for non-stiff models, `radau5` or `bdf` for stiff ones",
    ),
    (
        "RK23",
        "RK23 is not available: use `dopri5` (SciPy's RK45), which is more accurate at the same cost",
    ),
];

/// The method called `name`, in any letter case: Sinew's names ([`Method::name`]) or SciPy's
/// (`RK45` → `dopri5`, `DOP853`, `Radau` → `radau5`, `BDF`).
pub fn parse_method(name: &str) -> Result<Method, String> {
    if let Some(m) = Method::from_name(name) {
        return Ok(m);
    }
    if let Some((_, m)) = SCIPY_ALIASES
        .iter()
        .find(|(k, _)| k.eq_ignore_ascii_case(name))
    {
        return Ok(*m);
    }
    if let Some((_, why)) = NOT_HERE.iter().find(|(k, _)| k.eq_ignore_ascii_case(name)) {
        return Err((*why).to_owned());
    }
    Err(format!(
        "unknown method `{name}`: expected one of {}",
        method_names()
    ))
}

/// Every accepted method name, Sinew's then SciPy's aliases.
pub fn method_names() -> String {
    let mut v: Vec<String> = Method::ALL.iter().map(|m| m.name().to_owned()).collect();
    v.extend(
        SCIPY_ALIASES
            .iter()
            .map(|(k, m)| format!("{k} (= {})", m.name())),
    );
    v.join(", ")
}

/// The smallest relative tolerance used: below `100 ε` the error estimate is rounding noise and
/// the step size collapses (SciPy raises `rtol` to the same floor).
pub const RTOL_FLOOR: f64 = 100.0 * f64::EPSILON;

/// `--method`, `--rtol`, `--atol`.
#[derive(Args, Debug, Clone)]
pub struct SolverArgs {
    /// Integration method, any letter case: dopri5, tsit5, dop853, radau5, rodas5p, bdf, or
    /// SciPy's names RK45 (= dopri5), DOP853, Radau (= radau5), BDF.
    #[arg(long, default_value = "dopri5", value_parser = parse_method)]
    pub method: Method,
    /// Relative tolerance (positive; raised to 100·ε ≈ 2.2e-14 if smaller, with a warning).
    #[arg(long, default_value_t = 1e-6, allow_hyphen_values = true)]
    pub rtol: f64,
    /// Absolute tolerance (positive).
    #[arg(long, default_value_t = 1e-8, allow_hyphen_values = true)]
    pub atol: f64,
}

impl SolverArgs {
    /// The simulation options, or why the tolerances are refused; a warning is printed when
    /// `rtol` was raised to [`RTOL_FLOOR`].
    pub fn sim_options(&self) -> Result<SimOptions, Fail> {
        let (rtol, atol) = tolerances(self.rtol, self.atol)?;
        Ok(SimOptions {
            method: self.method,
            rtol,
            atol,
            ..SimOptions::default()
        })
    }
}

/// Checks `rtol` and `atol` (positive and finite) and raises `rtol` to [`RTOL_FLOOR`], warning
/// on stderr.
pub fn tolerances(rtol: f64, atol: f64) -> Result<(f64, f64), Fail> {
    use sinew::diagnose::number;
    let ok = |v: f64| v > 0.0 && v.is_finite();
    if !(ok(rtol) && ok(atol)) {
        return Err(bad(format!(
            "tolerances must be positive (rtol {}, atol {})",
            number(rtol),
            number(atol)
        )));
    }
    if rtol < RTOL_FLOOR {
        eprintln!(
            "sinew: warning: rtol {} is below what f64 can deliver; raised to {}",
            number(rtol),
            number(RTOL_FLOOR)
        );
        return Ok((RTOL_FLOOR, atol));
    }
    Ok((rtol, atol))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_in_any_case_and_scipy_aliases() {
        assert_eq!(parse_method("RK45"), Ok(Method::Dopri5));
        assert_eq!(parse_method("rk45"), Ok(Method::Dopri5));
        assert_eq!(parse_method("DOP853"), Ok(Method::Dop853));
        assert_eq!(parse_method("Radau"), Ok(Method::Radau5));
        assert_eq!(parse_method("BDF"), Ok(Method::Bdf));
        assert_eq!(parse_method("Rodas5P"), Ok(Method::Rodas5P));
        for m in Method::ALL {
            assert_eq!(parse_method(&m.name().to_uppercase()), Ok(m));
        }
        assert!(parse_method("LSODA").unwrap_err().contains("radau5"));
        assert!(parse_method("euler").unwrap_err().contains("dopri5"));
    }
}
