//! Synthetic solution files and output checks shared by the `plot_*` tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use hopper::io::{
    ModeName, ParamsRecord, SOLUTION_FORMAT, SolutionFile, SolverRecord, WeightsRecord,
};

/// A fresh, empty output directory for one test under cargo's per-target temp dir.
pub fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("plot")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// PROBLEM.md §1 default parameters.
pub fn params() -> ParamsRecord {
    ParamsRecord {
        m1: 1.0,
        m2: 1.0,
        l1: 1.0,
        l2: 1.0,
        i1: 1.0 / 12.0,
        i2: 1.0 / 12.0,
        g: 9.81,
        h: 0.01,
        actuation: "seed".into(),
        scheme: Default::default(),
    }
}

/// A plausible hop with `stance1` stance knots, `flight` flight knots and `stance2` stance
/// knots: the foot pinned at the origin in stance (the knee bending a little), a ballistic
/// arc of `apex` m and a turn of `rotation` rad in flight. Velocities are the differences of
/// the positions; the contact force holds the weight in stance with a landing impulse.
pub fn hop(
    task: &str,
    stance1: usize,
    flight: usize,
    stance2: usize,
    apex: f64,
    rotation: f64,
) -> SolutionFile {
    let p = params();
    let n = stance1 + flight + stance2;
    let h = p.h;
    let s = std::f64::consts::FRAC_PI_4;
    let x_init = [-0.5 * s.sin(), 0.5 * s.cos(), s, -s, 0.0, 0.0, 0.0, 0.0];
    let mut modes = Vec::with_capacity(n);
    let mut q = Vec::with_capacity(n);
    for k in 0..n {
        let stance = k < stance1 || k >= stance1 + flight;
        modes.push(if stance {
            ModeName::Stance
        } else {
            ModeName::Flight
        });
        let (th1, th2, lift) = if stance {
            // Crouch a little: θ1 moves, the foot stays at the origin.
            let phase = if k < stance1 {
                k as f64 / stance1 as f64
            } else {
                (n - k) as f64 / stance2 as f64
            };
            let bend = 0.15 * (std::f64::consts::PI * phase).sin();
            let turn = if k < stance1 { 0.0 } else { rotation };
            (s + bend + turn, -s - bend + turn, 0.0)
        } else {
            let u = (k - stance1 + 1) as f64 / (flight + 1) as f64;
            (
                s + rotation * u,
                -s + rotation * u,
                apex * 4.0 * u * (1.0 - u),
            )
        };
        // Link 1's centre is half a link above the foot along e(θ1); in flight the foot is lifted.
        let x = -0.5 * th1.sin();
        let y = 0.5 * th1.cos() + lift;
        q.push([x, y, th1, th2]);
    }
    let x: Vec<[f64; 8]> = (0..n)
        .map(|k| {
            let a = q[k];
            let b = if k + 1 < n { q[k + 1] } else { q[k] };
            let c = if k > 0 { q[k - 1] } else { q[k] };
            let v = |i: usize| (b[i] - c[i]) / (2.0 * h);
            [a[0], a[1], a[2], a[3], v(0), v(1), v(2), v(3)]
        })
        .collect();
    let weight = (p.m1 + p.m2) * p.g;
    let lambda: Vec<[f64; 2]> = (0..n - 1)
        .map(|k| match modes[k + 1] {
            ModeName::Flight => [0.0, 0.0],
            ModeName::Stance if k + 1 == stance1 + flight => [3.0, 8.0 * weight],
            ModeName::Stance => [
                2.0 * (k as f64 * 0.3).sin(),
                weight * (1.0 + 0.3 * (k as f64 * 0.2).cos()),
            ],
        })
        .collect();
    let u: Vec<[f64; 2]> = (0..n - 1)
        .map(|k| [5.0 * (k as f64 * 0.15).sin(), -3.0 * (k as f64 * 0.1).cos()])
        .collect();
    // PROBLEM.md §5's reference: x_init before, a parabola and a steady turn in flight, the
    // goal after (positions only here; velocities zero).
    let (k0, k1) = (stance1.saturating_sub(1) as f64, (stance1 + flight) as f64);
    let reference: Vec<[f64; 8]> = (0..n)
        .map(|k| {
            let s = ((k as f64 - k0) / (k1 - k0)).clamp(0.0, 1.0);
            let lift = if modes[k] == ModeName::Flight {
                apex * 4.0 * s * (1.0 - s)
            } else {
                0.0
            };
            let mut r = x_init;
            r[1] += lift;
            r[2] += rotation * s;
            r[3] += rotation * s;
            r
        })
        .collect();
    SolutionFile {
        format: SOLUTION_FORMAT.into(),
        task: task.into(),
        description: None,
        zero_controls: None,
        params: p,
        modes,
        x,
        u,
        lambda,
        reference,
        x_mid: None,
        nu: None,
        x_init,
        x_goal: Some(x_init),
        weights: WeightsRecord {
            q: vec![4.0; 8],
            r: vec![1.0; 2],
            qn: vec![4.0; 8],
        },
        solver: SolverRecord {
            name: "native-ipm".into(),
            status: hopper::io::RecordStatus::Converged,
            iterations: Some(17),
            solve_seconds: Some(0.004),
            cost: Some(123.4),
            max_constraint_violation: Some(1e-10),
            dual_infeasibility: Some(1e-9),
        },
        options: Default::default(),
        diagnostics: None,
        extra: Default::default(),
    }
}

/// The default synthetic vertical hop: 10 stance, 20 flight, 10 stance knots, 0.2 m apex.
pub fn vertical_hop() -> SolutionFile {
    hop("vertical-hop", 10, 20, 10, 0.2, 0.0)
}

/// A back flip on the paper's grid (30 stance, 50 flight, 20 stance knots): a full
/// counter-clockwise turn in flight.
pub fn back_flip() -> SolutionFile {
    hop("back-flip", 30, 50, 20, 0.375, 2.0 * std::f64::consts::PI)
}

/// The leg's points at knot k, computed here from PROBLEM.md §1 independently of the crate:
/// (foot, knee, hip, centre of mass).
pub fn leg(sol: &SolutionFile, k: usize) -> [[f64; 2]; 4] {
    let p = &sol.params;
    let [x, y, t1, t2, ..] = sol.x[k];
    let foot = [x + 0.5 * p.l1 * t1.sin(), y - 0.5 * p.l1 * t1.cos()];
    let knee = [x - 0.5 * p.l1 * t1.sin(), y + 0.5 * p.l1 * t1.cos()];
    let hip = [knee[0] - p.l2 * t2.sin(), knee[1] + p.l2 * t2.cos()];
    let c2 = [
        knee[0] - 0.5 * p.l2 * t2.sin(),
        knee[1] + 0.5 * p.l2 * t2.cos(),
    ];
    let m = p.m1 + p.m2;
    let com = [(p.m1 * x + p.m2 * c2[0]) / m, (p.m1 * y + p.m2 * c2[1]) / m];
    [foot, knee, hip, com]
}

/// Decodes a PNG and returns (width, height, number of distinct colours).
pub fn decode_png(path: &Path) -> (u32, u32, usize) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    let mut colours: Vec<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    (img.width(), img.height(), colours.len())
}

/// Parses an SVG file as XML and returns its text content (all `<text>` nodes joined by
/// newlines) and its root width and height attributes.
pub fn parse_svg(text: &str) -> (String, String, String) {
    let doc = roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("SVG is not XML: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.descendants().filter_map(|d| d.text()).collect::<String>())
        .collect();
    let attr = |a: &str| root.attribute(a).unwrap_or_default().to_string();
    (texts.join("\n"), attr("width"), attr("height"))
}

/// Every value of a `src=`, `href=` (also `xlink:href=`) attribute and of CSS `url(…)` in
/// an HTML text, plus the names of any `<link>` / `@import` / `<iframe>` / `<object>` used.
pub fn references(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    let lower = html.to_ascii_lowercase();
    for key in [
        "src=", "href=", "url(", "@import", "<link", "<iframe", "<object", "<embed",
    ] {
        let mut from = 0;
        while let Some(i) = lower[from..].find(key) {
            let start = from + i + key.len();
            let rest = &html[start..];
            let value: String = match rest.chars().next() {
                Some(q @ ('"' | '\'')) => rest[1..].chars().take_while(|&c| c != q).collect(),
                _ => rest
                    .chars()
                    .take_while(|&c| !c.is_whitespace() && c != ')' && c != '>')
                    .collect(),
            };
            out.push(format!("{key}{value}"));
            from = start;
        }
    }
    out
}

/// Asserts that an HTML page refers to nothing outside itself but relative local files.
pub fn assert_self_contained(html: &str) {
    for r in references(html) {
        let v = r.to_ascii_lowercase();
        assert!(
            !(v.contains("http:")
                || v.contains("https:")
                || v.contains("//")
                || v.contains("ftp:")),
            "external reference: {r}"
        );
        assert!(
            !v.starts_with("<link")
                && !v.starts_with("@import")
                && !v.starts_with("<iframe")
                && !v.starts_with("<object")
                && !v.starts_with("<embed"),
            "external resource element: {r}"
        );
    }
}

/// Extracts every `<svg …>…</svg>` element of an HTML text.
pub fn inline_svgs(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = html[from..].find("<svg") {
        let start = from + i;
        let end = html[start..]
            .find("</svg>")
            .map(|j| start + j + 6)
            .expect("unclosed <svg>");
        out.push(&html[start..end]);
        from = end;
    }
    out
}

/// A synthetic plan of the physical task `task` that its continuous replay (PROBLEM.md §9)
/// confirms: `plan` with its states replaced by those of the continuous replay of its
/// controls (so that replaying it again reproduces it), marked Hermite–Simpson (collocation
/// states at the midpoints of the knots, zero projections).
pub fn replay_confirmed(plan: &SolutionFile, task: &str) -> SolutionFile {
    let options = hopper::sim::ContinuousOptions::default();
    let replay = hopper::replay::replay_file(plan, &options).unwrap();
    let mut own = plan.clone();
    own.task = task.into();
    own.x = replay.replayed.x.clone();
    own.u = replay.replayed.u.clone();
    own.params.scheme = hopper::ocp::Scheme::HermiteSimpson;
    own.x_mid = Some(
        own.x
            .windows(2)
            .map(|w| std::array::from_fn(|i| 0.5 * (w[0][i] + w[1][i])))
            .collect(),
    );
    own.nu = Some(vec![[0.0; 2]; own.u.len()]);
    own
}
