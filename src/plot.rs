//! PNG plots of trajectories: one panel per series in a grid, time on the x axis.

use std::path::Path;

use plotters::prelude::*;

use crate::trajectory::Trajectory;

/// One panel: a title, a y-axis label and the lines (legend label, values at the trajectory's times).
#[derive(Debug, Clone)]
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// Y-axis label (quantity and unit).
    pub y_label: String,
    /// Lines drawn in this panel.
    pub lines: Vec<(String, Vec<f64>)>,
}

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write plot {path}: {message}")]
pub struct PlotError {
    /// The file.
    pub path: String,
    /// What the drawing backend said.
    pub message: String,
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Draws `panels` in a grid of `cols` columns against the times `t`, with a figure title.
pub fn plot_panels(
    path: &Path,
    title: &str,
    t: &[f64],
    panels: &[Panel],
    cols: usize,
) -> Result<(), PlotError> {
    let err = |e: &dyn std::fmt::Display| PlotError {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let (w, h) = (560 * cols as u32, 260 * rows as u32 + 50);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(title, ("sans-serif", 26))
        .map_err(|e| err(&e))?;
    let areas = root.split_evenly((rows, cols));
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    for (panel, area) in panels.iter().zip(areas) {
        let (mut lo, mut hi) = panel
            .lines
            .iter()
            .flat_map(|(_, v)| v.iter().copied())
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            (lo, hi) = (-1.0, 1.0);
        }
        // A flat series gets a visible band around it instead of an axis of identical labels.
        let span = hi - lo;
        let pad = if span > 1e-9 * hi.abs().max(lo.abs()).max(1e-300) {
            span * 0.08
        } else {
            0.1 * hi.abs().max(1.0)
        };
        let mut chart = ChartBuilder::on(&area)
            .caption(&panel.title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1.max(t0 + 1e-12), (lo - pad)..(hi + pad))
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(&panel.y_label)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .max_light_lines(2)
            .draw()
            .map_err(|e| err(&e))?;
        for (i, (label, v)) in panel.lines.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            chart
                .draw_series(LineSeries::new(
                    t.iter()
                        .copied()
                        .zip(v.iter().copied())
                        .filter(|(_, y)| y.is_finite()),
                    color.stroke_width(2),
                ))
                .map_err(|e| err(&e))?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        if panel.lines.len() > 1 || !panel.lines.iter().all(|(l, _)| l == &panel.title) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.3))
                .label_font(("sans-serif", 13))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(|e| err(&e))?;
        }
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// Every state of `traj` in its own panel, `cols` columns.
pub fn plot_states(
    path: &Path,
    title: &str,
    traj: &Trajectory,
    cols: usize,
) -> Result<(), PlotError> {
    let panels: Vec<Panel> = traj
        .state_names
        .iter()
        .enumerate()
        .map(|(i, name)| Panel {
            title: name.clone(),
            y_label: name.clone(),
            lines: vec![(name.clone(), traj.x.iter().map(|x| x[i]).collect())],
        })
        .collect();
    plot_panels(path, title, &traj.t, &panels, cols)
}
