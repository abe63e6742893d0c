//! Rendering, the CSV round trip and the report, through the public API.

use std::path::PathBuf;

use rodgas_plot::*;

/// A fresh, empty folder under the system temp dir, unique per test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rodgas-plot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A figure with every series kind, an inset, log axes, NaNs, zeros, negative
/// values and labels that need CSV quoting.
fn rich_figure() -> FigureSpec {
    let x: Vec<f64> = (1..=20).map(|i| 0.04 * i as f64).collect();
    let y: Vec<f64> = x.iter().map(|v| (-v * 3.0f64).exp()).collect();
    let mut e: Vec<f64> = y.iter().map(|v| 0.1 * v).collect();
    e[3] = f64::NAN;
    e[4] = 10.0; // reaches below zero on the log axis
    let mut y_bad = y.clone();
    y_bad[0] = 0.0;
    y_bad[1] = -1.0;
    y_bad[2] = f64::NAN;
    let main = Panel::new(
        Axis::linear("density", "ρσ", ""),
        Axis::log("probability density", "P(δx)", "1/σ"),
    )
    .series(
        Series::points("sim, r = 0.6 \"a\"", x.clone(), y_bad, Some(e))
            .color(1)
            .marker(Marker::TriangleUp),
    )
    .series(
        Series::line_markers(
            "dense",
            x.clone(),
            y.iter().map(|v| v * 1.1).collect(),
            None,
        )
        .color(2),
    )
    .series(Series::function(
        "theory",
        SeriesKind::Line,
        0.01,
        0.9,
        100,
        Scale::Linear,
        |v| (-3.0 * v).exp(),
    ))
    .series(Series::dashed("elastic", x.clone(), y.iter().map(|v| v * 0.5).collect()).color(6))
    .series(Series::guide("∝ k^{−1/2}", vec![0.1, 0.8], vec![1e-3, 1e-2]).color(3))
    .series(Series::points("", vec![0.5], vec![0.1], None).marker(Marker::Diamond));
    let inset = Panel::new(
        Axis::linear("", "ρσ", ""),
        Axis::linear("", "χ_T/χ_T^{el}", ""),
    )
    .series(Series::points(
        "ratio",
        x.clone(),
        x.iter().map(|v| 1.0 + v).collect(),
        Some(vec![0.05; 20]),
    ))
    .legend(Legend::Hidden);
    FigureSpec::new("rich", "A figure, with ⟨v^2⟩ & <markup>", main)
        .inset_auto(inset, 0.4, 0.4)
        .caption("Claims: T_g falls.\n\nMeasured: it does.")
        .size(600, 450) // small: debug-build tests stay fast
}

fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .expect("PNG header decodes");
    let mut buf = vec![0; dec.output_buffer_size().unwrap()];
    let info = dec.next_frame(&mut buf).expect("PNG data decodes");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn png_is_valid_and_shows_the_data() {
    let fig = rich_figure();
    let bytes = render_png(&fig).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let (w, h, px) = decode_png(&bytes);
    assert_eq!((w, h), (600, 450));
    assert_eq!(px.len(), (w * h * 3) as usize);
    // white background in the corner
    assert_eq!(&px[..3], &[255, 255, 255]);
    // plenty of pixels in the vermillion of series 1 (markers, error bars)
    let vermillion = px
        .chunks(3)
        .filter(|p| p[0] > 190 && (70..120).contains(&p[1]) && p[2] < 40)
        .count();
    assert!(vermillion > 150, "only {vermillion} vermillion pixels");
    // and the same pixels as render_rgb
    assert_eq!(px, render_rgb(&fig).unwrap());
}

#[test]
fn png_follows_the_requested_size() {
    let mut fig = rich_figure();
    fig.second = None;
    let fig = fig.size(DEFAULT_WIDTH, DEFAULT_HEIGHT);
    let (w, h, _) = decode_png(&render_png(&fig).unwrap());
    assert_eq!((w, h), (1000, 750));
    let (w, h, _) = decode_png(&render_png(&fig.size(640, 480)).unwrap());
    assert_eq!((w, h), (640, 480));
}

/// Checks that tags open and close in order (a small well-formedness check).
fn assert_balanced_tags(svg: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("every < has its >") + i;
        let tag = &rest[i + 1..j];
        rest = &rest[j + 1..];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.trim()),
                "mismatched </{name}>"
            );
        } else if !tag.ends_with('/') {
            stack.push(tag.split_whitespace().next().unwrap().to_string());
        }
    }
    assert!(stack.is_empty(), "unclosed tags {stack:?}");
}

#[test]
fn svg_is_well_formed_and_names_the_series() {
    let fig = rich_figure();
    let svg = render_svg(&fig).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..50]);
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("width=\"600\" height=\"450\""));
    assert_balanced_tags(&svg);
    let text = svg.replace('\u{a0}', " ");
    for label in [
        "sim, r = 0.6 &quot;a&quot;",
        "dense",
        "theory",
        "elastic",
        "A figure, with ⟨v",
        "&amp; &lt;markup&gt;",
    ] {
        assert!(text.contains(label), "SVG lacks {label:?}");
    }
    // sub/superscripts are separate runs: "P(δx)" then "[1/σ]"
    assert!(text.contains("χ") && text.contains(">\nel\n<"));
    // the inset's hidden legend does not show "ratio"
    assert!(!text.contains(">\nratio\n<"));
}

#[test]
fn rendering_is_deterministic() {
    let fig = rich_figure();
    assert!(render_svg(&fig).unwrap() == render_svg(&fig).unwrap());
    assert!(render_png(&fig).unwrap() == render_png(&fig).unwrap());
}

#[test]
fn log_axes_with_zeros_and_nothing_drawable_do_not_panic() {
    for (xs, ys) in [
        (vec![0.0, -1.0, 1.0], vec![0.0, 0.0, -3.0]),
        (vec![], vec![]),
        (vec![f64::NAN, f64::INFINITY], vec![1.0, 1.0]),
        (vec![1.0, 1.0], vec![5.0, 5.0]),
        (vec![1e-300, 1e300], vec![1e-300, 1e300]),
    ] {
        let fig = FigureSpec::new(
            "zeros",
            "",
            Panel::new(Axis::log("", "x", ""), Axis::log("", "y", ""))
                .series(Series::points(
                    "p",
                    xs.clone(),
                    ys.clone(),
                    Some(vec![1.0; xs.len()]),
                ))
                .series(Series::line("l", xs, ys)),
        )
        .size(400, 300);
        render_svg(&fig).unwrap();
        let (w, h, _) = decode_png(&render_png(&fig).unwrap());
        assert_eq!((w, h), (400, 300));
    }
}

#[test]
fn csv_round_trip_renders_the_same_files() {
    let dir = scratch("roundtrip");
    for fig in [
        rich_figure(),
        rich_figure().side_by_side(
            Panel::new(Axis::linear("a", "b", "c"), Axis::log("d", "e", "f"))
                .series(Series::points("q", vec![1.0, 2.0], vec![0.1, 1e-7], None)),
        ),
    ] {
        let written = write_figure(&fig, &dir).unwrap();
        assert_eq!(written.files, FigureFiles::for_name("rich"));
        let csv = std::fs::read_to_string(dir.join("rich.csv")).unwrap();
        assert!(csv.starts_with("panel,series,x,y,yerr\n"));
        assert!(csv.contains("NaN"));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("rich.json")).unwrap()).unwrap();
        for s in json["panel"]["series"].as_array().unwrap() {
            assert!(
                s.get("x").is_none() && s.get("y").is_none() && s.get("yerr").is_none(),
                "metadata JSON must not carry the data: {s}"
            );
        }

        let back = read_figure(&dir, "rich").unwrap();
        let same =
            render_svg(&back).unwrap() == std::fs::read_to_string(dir.join("rich.svg")).unwrap();
        assert!(same, "SVG re-rendered from CSV + JSON differs");
        let png_back = render_png(&back).unwrap();
        let png_file = std::fs::read(dir.join("rich.png")).unwrap();
        assert!(
            decode_png(&png_back).2 == decode_png(&png_file).2,
            "PNG pixels differ"
        );
        assert!(png_back == png_file, "PNG bytes differ");
        // the data come back bit for bit (NaN compared as NaN)
        for ((_, a), (_, b)) in fig.panels().into_iter().zip(back.panels()) {
            for (sa, sb) in a.series.iter().zip(&b.series) {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&sa.x), bits(&sb.x));
                assert_eq!(bits(&sa.y), bits(&sb.y));
                assert_eq!(sa.yerr.as_deref().map(bits), sb.yerr.as_deref().map(bits));
            }
        }
    }
    // no temporary files are left behind
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn edited_csv_changes_the_figure() {
    // the CSV really is the data behind the figure
    let fig = rich_figure();
    let csv = figure_csv(&fig).unwrap();
    let edited = csv.replacen("main,dense,0.04,", "main,dense,0.06,", 1);
    assert!(csv != edited);
    let back = figure_from_csv(&fig.without_data(), &edited, "rich.csv".as_ref()).unwrap();
    assert_eq!(back.panel.series[1].x[0], 0.06);
    assert!(render_svg(&back).unwrap() != render_svg(&fig).unwrap());
}

#[test]
fn bad_csv_is_reported_with_its_line() {
    let fig = rich_figure();
    let meta = fig.without_data();
    let err = figure_from_csv(
        &meta,
        "panel,series,x,y,yerr\nmain,nope,1,2,\n",
        "f.csv".as_ref(),
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("line 2") && err.to_string().contains("nope"),
        "{err}"
    );
    let err = figure_from_csv(
        &meta,
        "panel,series,x,y,yerr\nmain,dense,1,abc,\n",
        "f.csv".as_ref(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("y must be a number"), "{err}");
    let err = figure_from_csv(&meta, "a,b\n", "f.csv".as_ref()).unwrap_err();
    assert!(err.to_string().contains("header"), "{err}");
}

#[test]
fn invalid_figures_are_refused_with_the_rule() {
    let ok = rich_figure();
    ok.validate().unwrap();
    let cases: Vec<(FigureSpec, &str)> = vec![
        (
            {
                let mut f = ok.clone();
                f.panel.series[1].y.pop();
                f
            },
            "equal lengths",
        ),
        (
            {
                let mut f = ok.clone();
                f.panel.series[1].label = "theory".into();
                f
            },
            "unique",
        ),
        (
            {
                let mut f = ok.clone();
                f.name = "../x".into();
                f
            },
            "file stem",
        ),
        (
            {
                let mut f = ok.clone();
                f.panel.y.range = Some([0.0, 1.0]);
                f
            },
            "positive",
        ),
        (
            {
                let mut f = ok.clone();
                f.panel.x.range = Some([1.0, f64::NAN]);
                f
            },
            "finite",
        ),
        (
            {
                let mut f = ok.clone();
                f.width = 10;
                f
            },
            "width",
        ),
        (
            {
                let mut f = ok.clone();
                f.panel.series[0].yerr = Some(vec![1.0]);
                f
            },
            "yerr",
        ),
        (
            ok.clone().inset(
                Panel::new(Axis::linear("", "", ""), Axis::linear("", "", "")),
                0.8,
                0.0,
                0.5,
                0.5,
            ),
            "inset",
        ),
    ];
    for (fig, rule) in cases {
        let err = render_svg(&fig).unwrap_err();
        assert!(matches!(err, PlotError::Invalid { .. }), "{err}");
        assert!(
            err.to_string().contains(rule),
            "{err} should mention {rule:?}"
        );
        assert!(render_png(&fig).is_err() && figure_csv(&fig).is_err());
    }
}

#[test]
fn the_font_covers_the_symbols_of_the_paper() {
    let used = "ρσχγλπτδ⟨⟩−×±√∝ΔΣ²½ T_g k^{-1/2}";
    assert_eq!(font::missing_glyphs(used), Vec::<char>::new());
    assert_eq!(font::missing_glyphs("a\u{10FFFD}"), vec!['\u{10FFFD}']);
    assert_eq!(rich_figure().missing_glyphs(), Vec::<char>::new());
    let mut fig = rich_figure();
    fig.panel.x.unit = "漢".into();
    assert_eq!(fig.missing_glyphs(), vec!['漢']);
}

fn sample_checks() -> Vec<Check> {
    vec![
        Check::new(
            "T_g, r = 1",
            "rich",
            CheckKind::Exact,
            1.001,
            0.002,
            1.0,
            4.0,
        )
        .note("equilibrium"),
        Check::new(
            "P vs Eq. (pressure)",
            "rich",
            CheckKind::Approximate,
            0.9,
            0.01,
            1.0,
            4.0,
        )
        .note("<i>mean field</i>"),
        Check::new("kurtosis", "other", CheckKind::Exact, 3.0, 0.0, 3.0, 4.0),
    ]
}

#[test]
fn report_shows_every_figure_and_the_checks() {
    let dir = scratch("report");
    let a = write_figure(&rich_figure(), &dir).unwrap();
    let mut other = rich_figure();
    other.name = "other".into();
    other.title = "Other figure".into();
    let b = write_figure(&other, &dir).unwrap();
    let checks = sample_checks();
    write_checks_json(&dir.join("checks.json"), &checks).unwrap();
    let meta = ReportMeta {
        title: "Report T_g".into(),
        wall_time_seconds: Some(12.34),
        parameters: vec![("preset".into(), "<small>".into())],
        ..Default::default()
    };
    let path = write_index_html(&dir, &[a, b], &checks, &meta).unwrap();
    let html = std::fs::read_to_string(&path).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    for name in ["rich", "other"] {
        for ext in ["png", "svg", "csv", "json"] {
            assert!(
                html.contains(&format!("href=\"{name}.{ext}\""))
                    || html.contains(&format!("src=\"{name}.{ext}\"")),
                "{name}.{ext}"
            );
            assert!(dir.join(format!("{name}.{ext}")).exists());
        }
        assert!(html.contains(&format!("<img src=\"{name}.png\"")));
        assert!(html.contains(&format!("id=\"fig-{name}\"")));
    }
    // captions as paragraphs, markup as HTML, text escaped
    assert!(html.contains("<p>Claims: T<sub>g</sub> falls.</p>"));
    assert!(html.contains("A figure, with ⟨v<sup>2</sup>⟩ &amp; &lt;markup&gt;"));
    assert!(html.contains("&lt;i&gt;mean field&lt;/i&gt;") && !html.contains("<i>"));
    assert!(html.contains("&lt;small&gt;"));
    // the checks table: one row per check (+ per-figure tables), verdicts and z
    let all = &html[html.find("id=\"checks\"").unwrap()..];
    assert_eq!(all.matches("<tr><td>").count(), checks.len());
    assert!(all.contains("class=\"fail\">FAIL") && all.contains("class=\"pass\">pass"));
    assert!(all.contains("\u{2212}10.00")); // z of the approximate check
    assert!(html.contains("1 of 3 pass"));
    assert!(html.contains("12.3 s"));
    // self-contained: no scripts, no external style sheets or images
    assert!(!html.contains("<script") && !html.contains("<link") && !html.contains("http"));
    let back = read_checks_json(&dir.join("checks.json")).unwrap();
    assert_eq!(back.len(), 3);
    assert_eq!(back[0], checks[0]);
    assert!(back[2].z.is_nan() && !back[2].pass);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn writing_into_a_missing_folder_fails_cleanly() {
    let dir = scratch("missing").join("no/such/dir");
    let err = write_figure(&rich_figure(), &dir).unwrap_err();
    assert!(matches!(err, PlotError::Write { .. }), "{err}");
    assert!(err.to_string().contains("rich.csv"), "{err}");
}
