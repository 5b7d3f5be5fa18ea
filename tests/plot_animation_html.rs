//! The HTML player page: self-contained, its SVG parses, its data match the kinematics.

mod plot_support;

use hopper::plot::animation_html::write_animation_html;
use plot_support::{assert_self_contained, inline_svgs, leg, out_dir, vertical_hop};

fn data_json(html: &str) -> serde_json::Value {
    let start = html
        .find("<script type=\"application/json\" class=\"hp-data\">")
        .unwrap();
    let body = &html[start..];
    let open = body.find('>').unwrap() + 1;
    let close = body.find("</script>").unwrap();
    serde_json::from_str(&body[open..close]).unwrap()
}

#[test]
fn player_page_is_self_contained_and_carries_the_leg_of_every_knot() {
    let sol = vertical_hop();
    let path = out_dir("html").join("animation.html");
    let written = write_animation_html(&sol, &path).unwrap();
    assert_eq!(written, path);
    let html = std::fs::read_to_string(&path).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert_self_contained(&html);
    assert!(!html.contains("<script src") && !html.contains("<link"));

    // The leg drawing and the inline figure are both well-formed SVG.
    let svgs = inline_svgs(&html);
    assert_eq!(svgs.len(), 2);
    for svg in &svgs {
        roxmltree::Document::parse(svg).unwrap();
    }
    // Controls: play button, slider over every knot, speed choice.
    assert!(html.contains("class=\"hp-play\""));
    assert!(html.contains(&format!("max=\"{}\"", sol.num_knots() - 1)));
    assert!(html.contains("class=\"hp-speed\""));

    let data = data_json(&html);
    let n = sol.num_knots();
    for key in [
        "t", "foot", "knee", "hip", "com", "arrow", "force", "stance",
    ] {
        assert_eq!(data[key].as_array().unwrap().len(), n, "{key}");
    }
    for k in [0, 7, 15, n - 1] {
        let [foot, knee, hip, com] = leg(&sol, k);
        for (key, want) in [("foot", foot), ("knee", knee), ("hip", hip), ("com", com)] {
            for i in 0..2 {
                let got = data[key][k][i].as_f64().unwrap();
                assert!(
                    (got - want[i]).abs() < 2e-6,
                    "{key}[{k}][{i}] = {got}, want {}",
                    want[i]
                );
            }
        }
        assert!((data["t"][k].as_f64().unwrap() - 0.01 * k as f64).abs() < 1e-9);
    }
    // Body weight (m1+m2)g = a quarter of a leg length (0.5 m); stance force λ_{k−1} at
    // knot k.
    let weight = data["weight"].as_f64().unwrap();
    assert!((weight - 2.0 * 9.81).abs() < 1e-12);
    let k = 5;
    let arrow_y = data["arrow"][k][1].as_f64().unwrap();
    assert!((arrow_y - sol.lambda[k - 1][1] / weight * 0.5).abs() < 1e-5);
    // The landing impulse (8 body weights) is clipped to three body weights (1.5 m).
    let landing = 30;
    let a = &data["arrow"][landing];
    let len = a[0].as_f64().unwrap().hypot(a[1].as_f64().unwrap());
    assert!((len - 1.5).abs() < 1e-5, "clipped arrow {len}");
    assert_eq!(data["clipped"][landing], serde_json::Value::Bool(true));
    // Figure cursor geometry: four panels, inside the 900-px figure.
    let panels = data["panels"].as_array().unwrap();
    assert_eq!(panels.len(), 4);
    for p in panels {
        let (l, r) = (p["left"].as_i64().unwrap(), p["right"].as_i64().unwrap());
        assert!(0 < l && l < r && r < 900, "{p}");
    }
    eprintln!("animation.html: {} bytes", html.len());
}
