//! Models built natively (with `sinew-mech` and `sinew-bio`) turned into an [`OdeModel`].
//!
//! The usual way is [`OdeModel::from_system`]: the [`EquationsOfMotion`] a
//! [`System`](sinew_mech::System) formed, the world's arena, and the default values by name. The
//! lower-level [`OdeModel::from_parts`] takes hand-assembled pieces. Both check the shapes and that
//! every expression depends only on the declared time, states, inputs and parameters (the same
//! checks the SymPy importer makes).

use sinew_mech::EquationsOfMotion;
use sinew_sym::{Arena, Expr, FxHashMap, FxHashSet, Node};

use crate::error::Error;
use crate::model::{OdeModel, Partition};

/// Everything that defines a model, as expressions of one arena.
#[derive(Debug, Clone, Default)]
pub struct ModelParts {
    /// Model name.
    pub name: String,
    /// State atoms (dynamic symbols), in order.
    pub states: Vec<Expr>,
    /// Input atoms (dynamic symbols).
    pub inputs: Vec<Expr>,
    /// Parameter atoms (symbols).
    pub parameters: Vec<Expr>,
    /// Values of the parameters.
    pub parameter_values: Vec<f64>,
    /// Initial state.
    pub initial_state: Vec<f64>,
    /// `M`, row-major.
    pub mass_matrix: Vec<Vec<Expr>>,
    /// `F`.
    pub forcing: Vec<Expr>,
    /// Holonomic constraints.
    pub holonomic: Vec<Expr>,
    /// Velocity constraints.
    pub velocity_constraints: Vec<Expr>,
    /// Independent/dependent coordinates (indices into `states`).
    pub coordinates: Option<Partition>,
    /// Independent/dependent speeds.
    pub speeds: Option<Partition>,
    /// Named outputs.
    pub outputs: Vec<(String, Expr)>,
}

fn bad(what: String) -> Error {
    Error::Model(what)
}

/// The name of an atom: `q1` for `q1(t)`, `mA` for the symbol `mA`.
fn atom_name(a: &Arena, e: Expr, what: &str, dynamic: bool) -> Result<String, Error> {
    match (a.node(e), dynamic) {
        (Node::Dynamic(n, 0), true) | (Node::Symbol(n), false) => Ok(a.name_str(n)),
        _ => Err(bad(format!(
            "{what} `{}` must be a {}",
            a.display(e),
            if dynamic {
                "dynamic symbol"
            } else {
                "constant symbol"
            }
        ))),
    }
}

impl OdeModel {
    /// The model of a formed [`System`](sinew_mech::System): states `[q; u; actuator states]`
    /// (`q1`, `u1`, `a_biceps`, …), inputs (`e_biceps`, …), parameters and outputs (`l_MT_biceps`,
    /// `v_MT_biceps`, `F_T_biceps`, `F_M_biceps`, fibre quantities) named as SymPy names them,
    /// holonomic and velocity constraints with the independent/dependent partitions.
    ///
    /// `values` gives default values by name, SymPy's `p_vals` and `x0` in one list: every constant
    /// symbol of the equations needs one (the parameters are ordered as listed here), a state's
    /// value is its initial value (0 when not listed). A name that is neither is an error, as is a
    /// constant without a value. `arena` is the world's (`World::into_arena`).
    ///
    /// ```
    /// use sinew::OdeModel;
    /// use sinew_mech::{Particle, RigidBody, System, World};
    /// let w = World::new();
    /// let [m, l, g] = w.symbols_ex("m, l, g");
    /// let [q, u] = w.dynamicsymbols("q, u");
    /// let [n, b] = w.frames("N, B");
    /// let [o, p] = w.points("O, P");
    /// let mut sys = System::from_newtonian(&RigidBody::ground("ground", o, n));
    /// b.orient_axis(n, q, n.z())?;
    /// b.set_ang_vel(n, u * n.z());
    /// p.set_pos(o, -(l * b.y()));
    /// p.v2pt_theory(o, n, b)?;
    /// sys.add_coordinates([q])?.add_speeds([u])?.add_kdes([w.ex(u) - w.ex(q).dt()])?;
    /// sys.add_bodies([Particle::new("bob", p, m)])?;
    /// sys.apply_uniform_gravity(-(g * n.y()))?;
    /// let eoms = sys.form_eoms()?;
    /// drop(sys);
    /// let arena = w.into_arena();
    /// let model = OdeModel::from_system(
    ///     "pendulum", arena, &eoms,
    ///     &[("m", 1.0), ("l", 0.5), ("g", 9.81), ("q", 0.1)],
    /// )?;
    /// assert_eq!(model.state_names, ["q", "u"]);
    /// assert_eq!(model.parameter_names, ["m", "l", "g"]);
    /// assert_eq!(model.initial_state, [0.1, 0.0]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_system(
        name: &str,
        arena: Arena,
        eoms: &EquationsOfMotion,
        values: &[(&str, f64)],
    ) -> Result<OdeModel, Error> {
        let a = &arena;
        let atom = |e: Expr| -> String {
            match a.node(e) {
                Node::Dynamic(n, 0) | Node::Symbol(n) => a.name_str(n),
                _ => a.display(e).to_string(),
            }
        };
        let state_index: FxHashMap<String, usize> = eoms
            .states
            .iter()
            .enumerate()
            .map(|(i, &x)| (atom(x), i))
            .collect();
        let constant_index: FxHashMap<String, Expr> =
            eoms.constants.iter().map(|&c| (atom(c), c)).collect();
        let mut initial_state = vec![0.0; eoms.states.len()];
        let mut parameters = Vec::new();
        let mut parameter_values = Vec::new();
        let mut seen = FxHashSet::default();
        for &(key, v) in values {
            if !seen.insert(key) {
                return Err(bad(format!("`{key}` is given a value twice")));
            }
            if let Some(&i) = state_index.get(key) {
                initial_state[i] = v;
            } else if let Some(&c) = constant_index.get(key) {
                parameters.push(c);
                parameter_values.push(v);
            } else {
                return Err(bad(format!(
                    "`{key}` is given a value but is neither a state nor a constant of the \
                     equations (states: {}; constants: {})",
                    eoms.states
                        .iter()
                        .map(|&x| atom(x))
                        .collect::<Vec<_>>()
                        .join(", "),
                    eoms.constants
                        .iter()
                        .map(|&x| atom(x))
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        }
        let missing: Vec<String> = eoms
            .constants
            .iter()
            .filter(|c| !parameters.contains(c))
            .map(|&c| atom(c))
            .collect();
        if !missing.is_empty() {
            return Err(bad(format!(
                "the constants {} appear in the equations but have no value",
                missing.join(", ")
            )));
        }
        let (nq, nu) = (eoms.q.len(), eoms.u.len());
        let partition = |offset: usize, n: usize, dep: usize| {
            (dep > 0).then(|| Partition {
                independent: (offset..offset + n - dep).collect(),
                dependent: (offset + n - dep..offset + n).collect(),
            })
        };
        let parts = ModelParts {
            name: name.to_owned(),
            states: eoms.states.clone(),
            inputs: eoms.inputs.clone(),
            parameters,
            parameter_values,
            initial_state,
            mass_matrix: eoms.mass_matrix.clone(),
            forcing: eoms.forcing.clone(),
            holonomic: eoms.holonomic.clone(),
            velocity_constraints: eoms.velocity_constraints.clone(),
            coordinates: partition(0, nq, eoms.n_q_dependent),
            speeds: partition(nq, nu, eoms.n_u_dependent),
            outputs: eoms.outputs.clone(),
        };
        OdeModel::from_parts(arena, parts)
    }

    /// Assembles and checks a model from its parts.
    pub fn from_parts(arena: Arena, parts: ModelParts) -> Result<OdeModel, Error> {
        let a = &arena;
        let n = parts.states.len();
        let shape = |what: &str, expected: usize, got: usize| {
            if expected == got {
                Ok(())
            } else {
                Err(Error::Shape {
                    what: what.into(),
                    expected,
                    got,
                })
            }
        };
        shape("mass_matrix rows", n, parts.mass_matrix.len())?;
        for (i, row) in parts.mass_matrix.iter().enumerate() {
            shape(&format!("mass_matrix[{i}]"), n, row.len())?;
        }
        shape("forcing", n, parts.forcing.len())?;
        shape("initial_state", n, parts.initial_state.len())?;
        shape(
            "parameter_values",
            parts.parameters.len(),
            parts.parameter_values.len(),
        )?;
        let names = |v: &[Expr], what: &str, dynamic: bool| -> Result<Vec<String>, Error> {
            v.iter().map(|&e| atom_name(a, e, what, dynamic)).collect()
        };
        let state_names = names(&parts.states, "state", true)?;
        let input_names = names(&parts.inputs, "input", true)?;
        let parameter_names = names(&parts.parameters, "parameter", false)?;
        let declared: FxHashSet<Expr> = parts
            .states
            .iter()
            .chain(&parts.inputs)
            .chain(&parts.parameters)
            .copied()
            .chain([a.time()])
            .collect();
        let mut seen = FxHashSet::default();
        for e in parts
            .states
            .iter()
            .chain(&parts.inputs)
            .chain(&parts.parameters)
        {
            if !seen.insert(*e) {
                return Err(bad(format!("`{}` is declared twice", a.display(*e))));
            }
        }
        let fields = parts
            .mass_matrix
            .iter()
            .flatten()
            .chain(&parts.forcing)
            .chain(&parts.holonomic)
            .chain(&parts.velocity_constraints)
            .chain(parts.outputs.iter().map(|(_, e)| e));
        for &e in fields {
            if let Some(u) = a.atoms(&[e]).into_iter().find(|x| !declared.contains(x)) {
                return Err(bad(format!(
                    "`{}` appears in the equations but is not a declared state, input or parameter",
                    a.display(u)
                )));
            }
        }
        for (i, v) in parts.parameter_values.iter().enumerate() {
            if !v.is_finite() {
                return Err(bad(format!(
                    "parameter `{}` has the non-finite value {v}",
                    parameter_names[i]
                )));
            }
        }
        let time = a.time();
        Ok(OdeModel {
            name: parts.name,
            time,
            states: parts.states,
            state_names,
            inputs: parts.inputs,
            input_names,
            parameters: parts.parameters,
            parameter_names,
            mass_matrix: parts.mass_matrix,
            forcing: parts.forcing,
            holonomic: parts.holonomic,
            velocity_constraints: parts.velocity_constraints,
            coordinates: parts.coordinates,
            speeds: parts.speeds,
            parameter_values: parts.parameter_values,
            initial_state: parts.initial_state,
            outputs: parts.outputs,
            arena,
        })
    }
}
