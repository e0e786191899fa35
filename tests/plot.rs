//! The plot writer: PNG and SVG by extension, the layout's size, anti-aliased lines, labels with
//! units, no `-0` ticks, and the units the equations tell (the pictures themselves were looked at
//! when the layout was made; this guards what can be checked mechanically).
#![cfg(feature = "plot")]

use std::collections::HashSet;

use sinew::plot::{Layout, Panel, figure_size, plot_panels, plot_panels_with, state_units};

fn panels(t: &[f64]) -> Vec<Panel> {
    (0..3)
        .map(|k| Panel {
            title: format!("panel {k}"),
            y_label: "value [-]".into(),
            lines: vec![
                (
                    "sin".into(),
                    t.iter().map(|x| (x * (k + 1) as f64).sin()).collect(),
                ),
                ("flat".into(), vec![0.0; t.len()]),
            ],
        })
        .collect()
}

#[test]
fn writes_an_anti_aliased_png_grid() {
    let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
    let path = std::env::temp_dir().join(format!("sinew-plot-{}.png", std::process::id()));
    plot_panels(&path, "test", &t, &panels(&t), 2).unwrap();
    let img = image::open(&path).unwrap().to_rgb8();
    let layout = Layout {
        cols: 2,
        column_major: false,
    };
    assert_eq!(img.dimensions(), figure_size(3, layout));
    assert_eq!(figure_size(3, layout), (2 * 520, 2 * 210 + 44));
    // Anti-aliased: edges blend line and background colours, so there are many shades (an
    // aliased drawing has only the palette, black, greys of the grid and white).
    let shades: HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    assert!(shades.len() > 200, "{} colours", shades.len());
}

#[test]
fn writes_svg_with_units_and_without_negative_zero_ticks() {
    let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
    let path = std::env::temp_dir().join(format!("sinew-plot-{}.svg", std::process::id()));
    plot_panels_with(
        &path,
        "a title",
        &t,
        &panels(&t),
        Layout {
            cols: 2,
            column_major: true,
        },
    )
    .unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("<svg"));
    for s in ["a title", "value [-]", "time [s]", "panel 1", "flat"] {
        assert!(text.contains(s), "{s}");
    }
    assert!(!text.contains(">-0<") && !text.contains(">-0.0<"));
    // An unknown extension is refused, naming the supported ones.
    let e = plot_panels(&path.with_extension("pdf"), "x", &t, &panels(&t), 2).unwrap_err();
    assert!(e.to_string().contains(".png, .svg"), "{e}");
}

/// The tutorial's coordinates are angles (they sit inside `sin`/`cos`), its speeds their time
/// derivatives (the kinematic rows `q̇ = u`), its activations not stated by the equations.
#[test]
fn units_come_from_the_equations() {
    let (model, _) = sinew::tutorial::arm_lever().unwrap();
    let units = state_units(&model, &[]);
    for (name, unit) in model.state_names.iter().zip(&units) {
        let expected = match &name[..1] {
            "q" => Some("rad"),
            "u" => Some("rad/s"),
            _ => None,
        };
        assert_eq!(unit.as_deref(), expected, "{name}");
    }
    let over = state_units(&model, &[("q3".into(), "m".into())]);
    let i = model.state_names.iter().position(|n| n == "q3").unwrap();
    let j = model.state_names.iter().position(|n| n == "u3").unwrap();
    assert_eq!(over[i].as_deref(), Some("m"));
    assert_eq!(over[j].as_deref(), Some("m/s"));
}
