//! Scenario files (a standalone `--scenario` file, or `scenarios[*]` of a checks file) mapped onto
//! [`Scenario`]: JSON in, the typed scenario out, nothing else. Checking against a model is the
//! scenario's own job ([`Scenario::validate`]).
//!
//! A scenario file is an object with the keys `name`, `t_span`, `t_eval`, `initial_state`,
//! `parameter_values`, `input_schedule` and `make_consistent`, all optional. `initial_state` and
//! `parameter_values` are full arrays or objects of values by name
//! (`{"parameter_values": {"k": 5.0}}`). An unknown key is an error that names it and the nearest
//! valid key.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::ImportError;
use super::json;
use super::ordered::OrderedMap;
use crate::scenario::{InputSchedule, Scenario, Values};

/// The keys of a scenario object.
pub const SCENARIO_KEYS: [&str; 7] = [
    "name",
    "t_span",
    "t_eval",
    "initial_state",
    "parameter_values",
    "input_schedule",
    "make_consistent",
];

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    t_span: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    t_eval: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    initial_state: Option<RawValues>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    parameter_values: Option<RawValues>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    input_schedule: Option<RawSchedule>,
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    make_consistent: bool,
}

#[derive(Serialize)]
#[serde(untagged)]
enum RawValues {
    Vector(Vec<f64>),
    Named(OrderedMap<f64>),
}

/// An array of numbers, or an object of numbers by name.
impl<'de> Deserialize<'de> for RawValues {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = RawValues;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an array of numbers or an object of numbers by name")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                seq: A,
            ) -> Result<RawValues, A::Error> {
                Vec::deserialize(serde::de::value::SeqAccessDeserializer::new(seq))
                    .map(RawValues::Vector)
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<RawValues, A::Error> {
                OrderedMap::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(RawValues::Named)
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawSchedule {
    #[serde(rename = "type")]
    kind: ScheduleKind,
    #[serde(default)]
    breaks: Vec<f64>,
    values: Vec<Vec<f64>>,
}

#[derive(Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
enum ScheduleKind {
    PiecewiseConstant,
}

impl From<RawValues> for Values {
    fn from(v: RawValues) -> Values {
        match v {
            RawValues::Vector(v) => Values::Vector(v),
            RawValues::Named(m) => Values::Named(m.entries),
        }
    }
}

impl From<&Values> for RawValues {
    fn from(v: &Values) -> RawValues {
        match v {
            Values::Vector(v) => RawValues::Vector(v.clone()),
            Values::Named(m) => RawValues::Named(OrderedMap { entries: m.clone() }),
        }
    }
}

impl From<RawScenario> for Scenario {
    fn from(r: RawScenario) -> Scenario {
        Scenario {
            name: r.name,
            t_span: r.t_span,
            t_eval: r.t_eval,
            initial_state: r.initial_state.map(Into::into),
            parameter_values: r.parameter_values.map(Into::into),
            input_schedule: r.input_schedule.map(|s| match s.kind {
                ScheduleKind::PiecewiseConstant => {
                    InputSchedule::piecewise_constant(s.breaks, s.values)
                }
            }),
            make_consistent: r.make_consistent,
        }
    }
}

impl From<&Scenario> for RawScenario {
    fn from(s: &Scenario) -> RawScenario {
        RawScenario {
            name: s.name.clone(),
            t_span: s.t_span,
            t_eval: s.t_eval.clone(),
            initial_state: s.initial_state.as_ref().map(Into::into),
            parameter_values: s.parameter_values.as_ref().map(Into::into),
            input_schedule: s.input_schedule.as_ref().map(|s| RawSchedule {
                kind: ScheduleKind::PiecewiseConstant,
                breaks: s.breaks().to_vec(),
                values: s.values().to_vec(),
            }),
            make_consistent: s.make_consistent,
        }
    }
}

impl<'de> Deserialize<'de> for Scenario {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        RawScenario::deserialize(d).map(Into::into)
    }
}

impl Serialize for Scenario {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        RawScenario::from(self).serialize(s)
    }
}

impl<'de> Deserialize<'de> for InputSchedule {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        RawSchedule::deserialize(d).map(|s| match s.kind {
            ScheduleKind::PiecewiseConstant => {
                InputSchedule::piecewise_constant(s.breaks, s.values)
            }
        })
    }
}

impl Serialize for InputSchedule {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        RawSchedule {
            kind: ScheduleKind::PiecewiseConstant,
            breaks: self.breaks().to_vec(),
            values: self.values().to_vec(),
        }
        .serialize(s)
    }
}

/// A scenario of a checks file with the reference trajectory computed for it. Keys other than the
/// scenario's and these are ignored (checks files are written by SymPy-side tools that may add
/// their own).
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceRun {
    /// What was simulated.
    pub scenario: Scenario,
    /// How the reference was computed (method, tolerances, ...), as written.
    pub integrator: Option<serde_json::Value>,
    /// Sample times.
    pub t: Option<Vec<f64>>,
    /// `x[s][i]` is state `i` at `t[s]`.
    pub x: Option<Vec<Vec<f64>>>,
    /// Each output at every `t[s]`.
    pub outputs: Option<OrderedMap<Vec<f64>>>,
}

/// A checks-file run: the scenario's keys and the reference's, any other key ignored.
#[derive(Deserialize)]
struct RawRun {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    t_span: Option<[f64; 2]>,
    #[serde(default)]
    t_eval: Option<Vec<f64>>,
    #[serde(default)]
    initial_state: Option<RawValues>,
    #[serde(default)]
    parameter_values: Option<RawValues>,
    #[serde(default)]
    input_schedule: Option<RawSchedule>,
    #[serde(default)]
    make_consistent: bool,
    #[serde(default)]
    integrator: Option<serde_json::Value>,
    #[serde(default)]
    t: Option<Vec<f64>>,
    #[serde(default)]
    x: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    outputs: Option<OrderedMap<Vec<f64>>>,
}

impl<'de> Deserialize<'de> for ReferenceRun {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let r = RawRun::deserialize(d)?;
        let scenario = RawScenario {
            name: r.name,
            t_span: r.t_span,
            t_eval: r.t_eval,
            initial_state: r.initial_state,
            parameter_values: r.parameter_values,
            input_schedule: r.input_schedule,
            make_consistent: r.make_consistent,
        };
        Ok(ReferenceRun {
            scenario: scenario.into(),
            integrator: r.integrator,
            t: r.t,
            x: r.x,
            outputs: r.outputs,
        })
    }
}

impl Serialize for ReferenceRun {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::Error;
        let mut m = match serde_json::to_value(RawScenario::from(&self.scenario)) {
            Ok(serde_json::Value::Object(m)) => m,
            _ => return Err(S::Error::custom("a scenario serializes to an object")),
        };
        let mut put = |k: &str, v: serde_json::Result<serde_json::Value>| -> Result<(), S::Error> {
            m.insert(k.to_owned(), v.map_err(S::Error::custom)?);
            Ok(())
        };
        if let Some(i) = &self.integrator {
            put("integrator", Ok(i.clone()))?;
        }
        if let Some(t) = &self.t {
            put("t", serde_json::to_value(t))?;
        }
        if let Some(x) = &self.x {
            put("x", serde_json::to_value(x))?;
        }
        if let Some(o) = &self.outputs {
            put("outputs", serde_json::to_value(o))?;
        }
        m.serialize(s)
    }
}

/// Reads a scenario file (a JSON object with the keys of [`SCENARIO_KEYS`], all optional).
pub fn load_scenario(path: impl AsRef<Path>) -> Result<Scenario, ImportError> {
    parse_scenario(&json::read(path.as_ref())?)
}

/// Parses a scenario from JSON text.
pub fn parse_scenario(text: &str) -> Result<Scenario, ImportError> {
    super::json::parse_json(text)
}
