//! The trajectory figure: SVG parses, PNG decodes to the stated size, labels are present.

mod plot_support;

use hopper::plot::PlotError;
use hopper::plot::figures::write_figures;
use plot_support::{decode_png, out_dir, parse_svg, vertical_hop};

#[test]
fn figures_are_written_as_svg_and_png_with_title_labels_and_legend() {
    let sol = vertical_hop();
    let dir = out_dir("figures");
    let paths = write_figures(&sol, &dir).unwrap();
    assert_eq!(
        paths,
        vec![dir.join("trajectory.svg"), dir.join("trajectory.png")]
    );

    let svg = std::fs::read_to_string(&paths[0]).unwrap();
    let (text, w, h) = parse_svg(&svg);
    assert_eq!((w.as_str(), h.as_str()), ("900", "970"));
    for needle in [
        "vertical-hop — converged, 17 iterations, cost 123.4",
        "t [s]",
        "position [m]",
        "angle [rad]",
        "force [N]",
        "torque [N·m]",
        "θ1 ref.",
        "λy",
        "τ2",
        "stance",
    ] {
        assert!(text.contains(needle), "figure lacks the text {needle:?}");
    }

    let (pw, ph, colours) = decode_png(&paths[1]);
    assert_eq!((pw, ph), (900, 970));
    // Curves in eight colours, shading, anti-aliased text: far more than a blank canvas.
    assert!(colours > 50, "PNG has only {colours} colours");
}

#[test]
fn stance_shading_covers_the_stance_knots_only() {
    // Two stance phases → two shaded rectangles per panel, four panels.
    let sol = vertical_hop();
    let dir = out_dir("figures_shading");
    let paths = write_figures(&sol, &dir).unwrap();
    let svg = std::fs::read_to_string(&paths[0]).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let shaded = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("opacity") == Some("0.1"))
        .count();
    // 2 phases × 4 panels, plus one legend swatch per panel.
    assert_eq!(shaded, 2 * 4 + 4);
}

#[test]
fn an_invalid_solution_is_rejected_with_the_field_named() {
    let mut sol = vertical_hop();
    sol.u.pop();
    let err = write_figures(&sol, &out_dir("figures_invalid")).unwrap_err();
    assert!(matches!(err, PlotError::Solution { .. }), "{err}");
    assert!(err.to_string().contains("`u`"), "{err}");
}
