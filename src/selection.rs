//! A subset of a model's named outputs with its own kernel, for runs that read only some of them
//! (a sweep whose metrics name one muscle force need not evaluate the other outputs at every
//! sample).

use std::sync::OnceLock;

use sinew_jit::{CompileOptions, JitError, Kernel};

use crate::compile::{CompiledModel, with_x2};
use crate::error::Error;

/// Some of a [`CompiledModel`]'s named outputs and the outputs kernel cut down to them
/// ([`sinew_jit::Ir::keep_outputs`]: the same instructions for each kept output, the rest
/// removed). Give it to [`crate::Simulator::with_output_selection`] or
/// [`crate::PairSimulator::with_output_selection`]; trajectories then carry these outputs only, in
/// this order. Cheap to share across threads by reference.
pub struct OutputSelection {
    names: Vec<String>,
    indices: Vec<usize>,
    kernel: Kernel,
    kernel_x2: OnceLock<Result<Kernel, JitError>>,
}

impl OutputSelection {
    /// The selected outputs' names, in the order trajectories list them.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The selected outputs' positions among the model's outputs.
    pub fn indices(&self) -> &[usize] {
        &self.indices
    }

    /// The cut-down outputs kernel (one lane).
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// The cut-down kernel with its two-lane (`f64x2`) variant, compiled on first call.
    pub fn kernel_x2(&self) -> Result<&Kernel, Error> {
        with_x2(&self.kernel_x2, &self.kernel)
    }
}

impl CompiledModel {
    /// The outputs named in `names` (in that order), compiled into their own kernel; an unknown
    /// name is an [`Error::Model`] listing the model's outputs. Compiling costs about as much as
    /// the full outputs kernel's share of [`CompiledModel::new`] (a few milliseconds for the
    /// tutorial), once per selection.
    pub fn select_outputs(&self, names: &[&str]) -> Result<OutputSelection, Error> {
        let indices = names
            .iter()
            .map(|n| {
                self.output_names
                    .iter()
                    .position(|m| m == n)
                    .ok_or_else(|| {
                        Error::Model(format!(
                            "no output `{n}`; the model's outputs are {}",
                            self.output_names.join(", ")
                        ))
                    })
            })
            .collect::<Result<Vec<usize>, Error>>()?;
        let ir = self.outputs.ir().keep_outputs(0, &indices)?;
        Ok(OutputSelection {
            names: names.iter().map(|n| (*n).to_owned()).collect(),
            indices,
            kernel: Kernel::from_ir(ir, &CompileOptions::default())?,
            kernel_x2: OnceLock::new(),
        })
    }
}
