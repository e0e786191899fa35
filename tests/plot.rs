//! The plot writer produces a PNG of the requested layout (the pictures themselves were looked at
//! by eye when the layout was made; this guards the file and its size).

use sinew::plot::{Panel, plot_panels};

#[test]
fn writes_a_png_grid() {
    let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
    let panels: Vec<Panel> = (0..3)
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
        .collect();
    let path = std::env::temp_dir().join(format!("sinew-plot-{}.png", std::process::id()));
    plot_panels(&path, "test", &t, &panels, 2).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR: width and height, big-endian, at bytes 16..24: 2 columns of 560 px, 2 rows of 260 px + title
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((w, h), (1120, 2 * 260 + 50));
}
