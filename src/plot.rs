//! Plots of trajectories for a paper: PNG or SVG by the file's extension, one panel per quantity
//! in a grid, time on the shared x axis (labelled on the bottom panel of each column only).
//!
//! - PNG is drawn at three times its size and averaged down 3 × 3, so lines and text are
//!   anti-aliased; SVG is vector (anti-aliased by the viewer).
//! - Every y axis carries its unit (`q1 [deg]`); tick labels have as many decimals as the tick
//!   spacing needs, never `-0.0`, and switch to `1.5e-6` form for very large or small values.
//! - A panel with several lines has its legend in the margin above the data, never over it; a
//!   panel's title is drawn only when it says more than its y label.
//! - [`plot_states`] lays the states out column by column (the tutorial's 5 × 2 figure for its ten
//!   states), angles in degrees unless asked for radians, with units from [`state_units`].

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::model::OdeModel;
use crate::trajectory::Trajectory;

/// One panel: a title, a y-axis label and the lines (legend label, values at the trajectory's times).
#[derive(Debug, Clone)]
pub struct Panel {
    /// Panel title (not drawn when the y label starts with it).
    pub title: String,
    /// Y-axis label (quantity and unit).
    pub y_label: String,
    /// Lines drawn in this panel.
    pub lines: Vec<(String, Vec<f64>)>,
}

/// How panels fill the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of columns.
    pub cols: usize,
    /// Fill column by column (the tutorial's `axes.T.flatten()`) instead of row by row.
    pub column_major: bool,
}

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The extension names no format the plotter writes.
    #[error("cannot write plot `{}`: unsupported extension; supported: {PLOT_FORMATS}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
    },
    /// The drawing backend failed.
    #[error("cannot write plot `{}`: {message}", path.display())]
    Draw {
        /// The file.
        path: PathBuf,
        /// What the backend said.
        message: String,
    },
}

/// The plot formats, by extension.
pub const PLOT_FORMATS: &str = ".png, .svg";

/// Whether `path` names a plot format this module writes ([`PLOT_FORMATS`]), checked before the
/// work whose results it will show.
pub fn check_extension(path: &Path) -> Result<(), PlotError> {
    ext(path).map(|_| ())
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Png,
    Svg,
}

fn ext(path: &Path) -> Result<Kind, PlotError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("png") => Ok(Kind::Png),
        Some("svg") => Ok(Kind::Svg),
        _ => Err(PlotError::Unsupported {
            path: path.to_owned(),
        }),
    }
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Panel size in pixels (at scale 1) and the figure title's height.
const PANEL: (u32, u32) = (520, 210);
const TITLE_H: u32 = 44;
/// Supersampling factor of PNG output.
const SUPERSAMPLE: u32 = 3;

/// The figure's size in pixels for `n` panels in `layout`.
pub fn figure_size(n: usize, layout: Layout) -> (u32, u32) {
    let cols = layout.cols.max(1);
    let rows = n.div_ceil(cols).max(1);
    (PANEL.0 * cols as u32, PANEL.1 * rows as u32 + TITLE_H)
}

/// Draws `panels` against the times `t` with a figure title, row by row in `cols` columns.
pub fn plot_panels(
    path: &Path,
    title: &str,
    t: &[f64],
    panels: &[Panel],
    cols: usize,
) -> Result<(), PlotError> {
    plot_panels_with(
        path,
        title,
        t,
        panels,
        Layout {
            cols,
            column_major: false,
        },
    )
}

/// Draws `panels` against the times `t` with a figure title, in `layout`, as PNG or SVG by
/// `path`'s extension.
pub fn plot_panels_with(
    path: &Path,
    title: &str,
    t: &[f64],
    panels: &[Panel],
    layout: Layout,
) -> Result<(), PlotError> {
    let kind = ext(path)?;
    let err = |message: String| PlotError::Draw {
        path: path.to_owned(),
        message,
    };
    let (w, h) = figure_size(panels.len(), layout);
    match kind {
        Kind::Svg => {
            let root = SVGBackend::new(path, (w, h)).into_drawing_area();
            draw(&root, 1.0, title, t, panels, layout).map_err(err)?;
            root.present().map_err(|e| err(e.to_string()))
        }
        Kind::Png => {
            let s = SUPERSAMPLE;
            let (bw, bh) = (w * s, h * s);
            let mut big = vec![255u8; (bw * bh * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut big, (bw, bh)).into_drawing_area();
                draw(&root, f64::from(s), title, t, panels, layout).map_err(err)?;
                root.present().map_err(|e| err(e.to_string()))?;
            }
            let small = downsample(&big, bw as usize, bh as usize, s as usize);
            image::save_buffer_with_format(
                path,
                &small,
                w,
                h,
                image::ColorType::Rgb8,
                image::ImageFormat::Png,
            )
            .map_err(|e| err(e.to_string()))
        }
    }
}

/// Averages `s × s` blocks of an RGB buffer `w × h`.
fn downsample(big: &[u8], w: usize, h: usize, s: usize) -> Vec<u8> {
    let (sw, sh) = (w / s, h / s);
    let mut out = vec![0u8; sw * sh * 3];
    let n = (s * s) as u32;
    for y in 0..sh {
        for x in 0..sw {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..s {
                    let row = (y * s + dy) * w;
                    for dx in 0..s {
                        sum += u32::from(big[(row + x * s + dx) * 3 + c]);
                    }
                }
                out[(y * sw + x) * 3 + c] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    out
}

/// Tick spacing plotters will roughly use for `n` ticks over `span`: 1, 2 or 5 times a power of
/// ten.
fn nice_step(span: f64, n: f64) -> f64 {
    let raw = span / n;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * p)
}

/// A tick label for `v` on an axis whose ticks are `step` apart: enough decimals for the step,
/// `0` for values that round to zero (never `-0.0`), `e` notation for very large or small ones.
pub fn tick_label(v: f64, step: f64) -> String {
    let mag = v.abs().max(step.abs());
    if v.abs() < step.abs() * 1e-6 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&mag) {
        // Mantissa digits down to the step's leading digit: 1.5e-6 with a step of 5e-7 needs one.
        let digits =
            ((v.abs().log10().floor() - step.abs().log10().floor()).max(0.0) as usize).min(6);
        let s = format!("{v:.digits$e}");
        return s;
    }
    let decimals = (-step.abs().log10()).ceil().max(0.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        s
    }
}

/// The axis range of the finite values of `lines`, padded; a flat series gets a visible band.
fn y_range(lines: &[(String, Vec<f64>)]) -> (f64, f64) {
    let (mut lo, mut hi) = lines
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-9 * hi.abs().max(lo.abs()).max(1e-300) {
        span * 0.06
    } else {
        0.1 * hi.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    title: &str,
    t: &[f64],
    panels: &[Panel],
    layout: Layout,
) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let px = |v: f64| (v * s).round() as i32;
    let upx = |v: f64| (v * s).round() as u32;
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (head, body) = root.split_vertically(upx(f64::from(TITLE_H)));
    let (hw, hh) = head.dim_in_pixel();
    head.draw(&Text::new(
        title.to_owned(),
        (hw as i32 / 2, hh as i32 / 2),
        TextStyle::from(("sans-serif", 20.0 * s).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center)),
    ))
    .map_err(|x| e(&x))?;
    let cols = layout.cols.max(1);
    let n = panels.len();
    let rows = n.div_ceil(cols).max(1);
    let areas = body.split_evenly((rows, cols));
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let t_step = nice_step(t1 - t0, 6.0);
    for (k, panel) in panels.iter().enumerate() {
        let (r, c) = if layout.column_major {
            (k % rows, k / rows)
        } else {
            (k / cols, k % cols)
        };
        // The bottom panel of its column carries the time axis's labels.
        let bottom = if layout.column_major {
            r == rows - 1 || k == n - 1
        } else {
            r == rows - 1 || k + cols >= n
        };
        let area = &areas[r * cols + c];
        let caption = !panel.title.is_empty() && !panel.y_label.starts_with(&panel.title);
        let legend = panel.lines.len() > 1;
        let top = if caption || legend { 24.0 } else { 10.0 };
        let (lo, hi) = y_range(&panel.lines);
        let y_step = nice_step(hi - lo, 5.0);
        let mut chart = ChartBuilder::on(area)
            .margin_top(upx(top))
            .margin_right(upx(14.0))
            .margin_left(upx(6.0))
            .margin_bottom(upx(4.0))
            .x_label_area_size(upx(if bottom { 38.0 } else { 6.0 }))
            .y_label_area_size(upx(76.0))
            .build_cartesian_2d(t0..t1, lo..hi)
            .map_err(|x| e(&x))?;
        let x_fmt = |v: &f64| {
            if bottom {
                tick_label(*v, t_step)
            } else {
                String::new()
            }
        };
        let y_fmt = |v: &f64| tick_label(*v, y_step);
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(7)
            .y_labels(6)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .y_desc(panel.y_label.as_str())
            .label_style(("sans-serif", 12.0 * s))
            .axis_desc_style(("sans-serif", 13.0 * s))
            .bold_line_style(RGBColor(225, 225, 225).stroke_width(upx(1.0).max(1)))
            .light_line_style(TRANSPARENT)
            .axis_style(RGBColor(90, 90, 90).stroke_width(upx(1.0).max(1)))
            .set_all_tick_mark_size(upx(4.0));
        if bottom {
            mesh.x_desc("time [s]");
        }
        mesh.draw().map_err(|x| e(&x))?;
        for (i, (_, v)) in panel.lines.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            // A line through the finite samples, broken where a value is not finite.
            let mut run: Vec<(f64, f64)> = Vec::new();
            let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
            for (&x, &y) in t.iter().zip(v) {
                if y.is_finite() {
                    run.push((x, y));
                } else if !run.is_empty() {
                    runs.push(std::mem::take(&mut run));
                }
            }
            runs.push(run);
            for r in runs.into_iter().filter(|r| !r.is_empty()) {
                chart
                    .draw_series(LineSeries::new(r, color.stroke_width(upx(1.6).max(1))))
                    .map_err(|x| e(&x))?;
            }
        }
        // Caption and legend in the top margin, outside the data.
        let (aw, _) = area.dim_in_pixel();
        let y_text = px(top / 2.0 + 1.0);
        let mut x = px(82.0);
        let font = TextStyle::from(("sans-serif", 13.0 * s).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center));
        if caption {
            area.draw(&Text::new(
                panel.title.clone(),
                (x, y_text),
                font.clone().color(&BLACK),
            ))
            .map_err(|x| e(&x))?;
            let (tw, _) = area
                .estimate_text_size(&panel.title, &font)
                .map_err(|x| e(&x))?;
            x += tw as i32 + px(16.0);
        }
        if legend {
            for (i, (label, _)) in panel.lines.iter().enumerate() {
                let color = COLORS[i % COLORS.len()];
                area.draw(&PathElement::new(
                    vec![(x, y_text), (x + px(18.0), y_text)],
                    color.stroke_width(upx(2.0)),
                ))
                .map_err(|x| e(&x))?;
                x += px(22.0);
                area.draw(&Text::new(
                    label.clone(),
                    (x, y_text),
                    font.clone().color(&BLACK),
                ))
                .map_err(|x| e(&x))?;
                let (tw, _) = area.estimate_text_size(label, &font).map_err(|x| e(&x))?;
                x += tw as i32 + px(14.0);
                if x > aw as i32 {
                    break;
                }
            }
        }
    }
    Ok(())
}

/// The unit of each state of `model`, as far as the equations tell it:
/// - a state that occurs in the argument of a `sin`, `cos` or `tan` (through sums and products
///   only) is an angle, `rad` (a translation never sits inside a trigonometric function);
/// - a state `j` that is the time derivative of a state `i` (row `i` of `M` is the unit row `e_i`
///   and `F_i` is `x_j`, a kinematic equation) has `i`'s unit per second;
/// - anything else is `None` (not stated by the model; give it with `overrides`).
///
/// `overrides` (state name → unit) come first; a derivative of an overridden state gets its unit
/// per second.
pub fn state_units(model: &OdeModel, overrides: &[(String, String)]) -> Vec<Option<String>> {
    use sinew_sym::{Func, Node};
    let a = &model.arena;
    let n = model.n_states();
    let index: std::collections::HashMap<sinew_sym::Expr, usize> = model
        .states
        .iter()
        .enumerate()
        .map(|(i, &e)| (e, i))
        .collect();
    let mut angle = vec![false; n];
    let mut seen = std::collections::HashSet::new();
    let mut stack: Vec<(sinew_sym::Expr, bool)> = model
        .mass_matrix
        .iter()
        .flatten()
        .chain(&model.forcing)
        .chain(&model.holonomic)
        .chain(&model.velocity_constraints)
        .chain(model.outputs.iter().map(|(_, e)| e))
        .map(|&e| (e, false))
        .collect();
    while let Some((e, trig)) = stack.pop() {
        if !seen.insert((e, trig)) {
            continue;
        }
        match a.node(e) {
            Node::Func(Func::Sin | Func::Cos | Func::Tan, arg) => stack.push((arg, true)),
            Node::Add(_) | Node::Mul(_) => a.node(e).for_each_child(|c| stack.push((c, trig))),
            Node::Dynamic(..) => {
                if let (true, Some(&i)) = (trig, index.get(&e)) {
                    angle[i] = true;
                }
            }
            other => other.for_each_child(|c| stack.push((c, false))),
        }
    }
    let mut units: Vec<Option<String>> = (0..n)
        .map(|i| {
            overrides
                .iter()
                .find(|(k, _)| *k == model.state_names[i])
                .map(|(_, u)| u.clone())
                .or_else(|| angle[i].then(|| "rad".to_owned()))
        })
        .collect();
    // Kinematic rows: M[i] = e_i and F[i] = x_j make x_j the derivative of x_i.
    let is_num = |e, v: f64| matches!(a.node(e), Node::Num(c) if c.to_f64() == v);
    for i in 0..n {
        let row = &model.mass_matrix[i];
        let unit_row = (0..n).all(|k| is_num(row[k], if k == i { 1.0 } else { 0.0 }));
        if let (true, Some(&j)) = (unit_row, index.get(&model.forcing[i])) {
            let overridden = overrides.iter().any(|(k, _)| *k == model.state_names[j]);
            if !overridden && units[j].is_none() {
                units[j] = units[i].as_ref().map(|u| format!("{u}/s"));
            }
        }
    }
    units
}

/// A state's axis label and the factor its values are shown multiplied by: radians in degrees
/// unless `radians`, `1` shown as `[-]`, an unknown unit as `[model units]`.
pub fn axis_label(name: &str, unit: Option<&str>, radians: bool) -> (String, f64) {
    let deg = 180.0 / std::f64::consts::PI;
    match unit {
        Some("rad") if !radians => (format!("{name} [deg]"), deg),
        Some("rad/s") if !radians => (format!("{name} [deg/s]"), deg),
        Some("1") | Some("") => (format!("{name} [-]"), 1.0),
        Some(u) => (format!("{name} [{u}]"), 1.0),
        None => (format!("{name} [model units]"), 1.0),
    }
}

/// Every state of `traj` in its own panel, filled column by column into `cols` columns (the
/// tutorial's layout), labelled with `units` (one per state, see [`state_units`]), angles in
/// degrees unless `radians`.
pub fn plot_states(
    path: &Path,
    title: &str,
    traj: &Trajectory,
    units: &[Option<String>],
    radians: bool,
    cols: usize,
) -> Result<(), PlotError> {
    let panels: Vec<Panel> = traj
        .state_names
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let (label, factor) =
                axis_label(name, units.get(i).and_then(|u| u.as_deref()), radians);
            Panel {
                title: name.clone(),
                y_label: label,
                lines: vec![(name.clone(), traj.x.iter().map(|x| x[i] * factor).collect())],
            }
        })
        .collect();
    plot_panels_with(
        path,
        title,
        &traj.t,
        &panels,
        Layout {
            cols,
            column_major: true,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_no_negative_zero() {
        assert_eq!(tick_label(-1e-17, 0.5), "0");
        assert_eq!(tick_label(-0.0, 0.2), "0");
        assert_eq!(tick_label(-0.4, 0.2), "-0.4");
        assert_eq!(tick_label(2.0, 0.5), "2.0");
        assert_eq!(tick_label(20.0, 10.0), "20");
        assert_eq!(tick_label(1.5e-6, 5e-7), "1.5e-6");
        assert_eq!(tick_label(2e6, 1e6), "2e6");
    }
}
