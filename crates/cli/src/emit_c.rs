//! `sinew emit-c`: the model's kernels as one C translation unit and its header.

use std::path::PathBuf;

use clap::Args;
use sinew::CompiledModel;

use crate::fail::{Fail, bad};
use crate::input::{load, write_text};

/// `sinew emit-c`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:
  sinew emit-c @tutorial --out arm.c   # writes arm.c and arm.h (kernels, array layouts)
  cc -std=c99 -O2 -ffp-contract=off -DSINEW_MAIN arm.c -o arm -lm
  ./arm                                # lists the kernels and the numbers of a record
  ./arm rhs < records.txt              # one line of xdot per record of t, x, r, p")]
pub struct EmitCArgs {
    /// The model file, or `@tutorial` for the tutorial model derived natively.
    pub model: PathBuf,
    /// Write the source to this `NAME.c` and the header to `NAME.h` beside it (default: the
    /// source on stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `sinew emit-c`.
pub fn run(a: &EmitCArgs) -> Result<(), Fail> {
    let (model, _) = load(&a.model)?;
    let compiled = CompiledModel::new(&model)?;
    match &a.out {
        None => write_text("-", compiled.c_unit("sinew_model").source.trim_end()),
        Some(path) => {
            if path.extension().and_then(|e| e.to_str()) != Some("c") {
                return Err(bad(format!(
                    "emit-c --out {}: expected a file name ending in .c (the header is written beside it as .h)",
                    path.display()
                )));
            }
            let stem = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let unit: String = stem
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect();
            let c = compiled.c_unit(&unit);
            let header = path.with_extension("h");
            for (p, text) in [(path, &c.source), (&header, &c.header)] {
                std::fs::write(p, text)
                    .map_err(|e| bad(format!("cannot write {}: {e}", p.display())))?;
            }
            Ok(())
        }
    }
}
