//! Path series: trajectories coloured point by point by a value.

use rodgas_plot::*;

fn figure(values: Vec<f64>) -> FigureSpec {
    // Two horizontal trajectories across the panel: the first slow-to-fast
    // leftward (negative values), the second rightward (positive).
    let x: Vec<f64> = (0..=50).map(|i| i as f64 / 50.0).collect();
    let n = x.len();
    let panel = Panel::new(
        Axis::linear("", "x", ""),
        Axis::linear("", "t", "").range(0.0, 1.0),
    )
    .legend(Legend::Hidden)
    .series(Series::path(
        "a",
        x.clone(),
        vec![0.3; n],
        values.clone(),
        [-1.0, 1.0],
    ))
    .series(Series::path(
        "b",
        x,
        vec![0.7; n],
        values.iter().map(|v| -v).collect(),
        [-1.0, 1.0],
    ));
    FigureSpec::new("paths", "", panel).size(400, 300)
}

/// The colour scale runs blue - grey - red and clamps beyond its ends.
#[test]
fn value_colors_span_the_diverging_scale() {
    assert_eq!(value_color(0.0), [33, 102, 172]);
    assert_eq!(value_color(0.5), [190, 190, 190]);
    assert_eq!(value_color(1.0), [178, 24, 43]);
    assert_eq!(value_color(-3.0), value_color(0.0));
    assert_eq!(value_color(f64::NAN), value_color(0.5));
}

/// The blue end colours one line and the red end the other; the figure's
/// JSON metadata keeps the values, so it renders again from JSON + CSV to
/// the same pixels.
#[test]
fn paths_are_drawn_in_their_values_colours_and_round_trip() {
    let spec = figure(vec![-1.0; 51]);
    let rgb = render_rgb(&spec).unwrap();
    let (w, h) = (spec.width as usize, spec.height as usize);
    // Thin lines blend with the white background when the PNG is averaged
    // down, so count pixels by hue: clearly more blue than red, or the reverse.
    let count = |f: fn(i32, i32) -> bool| {
        rgb.chunks_exact(3)
            .filter(|p| f(i32::from(p[0]), i32::from(p[2])))
            .count()
    };
    let blue = count(|r, b| b > r + 40);
    let red = count(|r, b| r > b + 40);
    assert!(
        blue > w / 4 && red > w / 4,
        "blue {blue}, red {red} of {w} x {h}"
    );
    let dir = std::env::temp_dir().join(format!("rodgas-plot-path-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    write_figure(&spec, &dir).unwrap();
    let back = read_figure(&dir, "paths").unwrap();
    assert_eq!(render_rgb(&back).unwrap(), rgb);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Values of the wrong length, or without a valid range, are refused.
#[test]
fn path_values_are_validated() {
    let mut spec = figure(vec![0.0; 50]);
    assert!(spec.validate().is_err());
    spec = figure(vec![0.0; 51]);
    spec.panel.series[0].value_range = Some([1.0, 1.0]);
    let e = spec.validate().unwrap_err().to_string();
    assert!(e.contains("value_range"), "{e}");
}
