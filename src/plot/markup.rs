//! Text helpers for titles and HTML: escaping, number formatting, safe file names.

use crate::io::SolutionFile;

/// Escapes `&`, `<`, `>`, `"` and `'` for HTML text and attribute values.
pub(crate) fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            other => out.push(other),
        }
    }
    out
}

/// JSON text that is safe inside an HTML `<script>` element (no `<`, `>` or `&` left).
pub(crate) fn json_for_script(json: &str) -> String {
    json.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

/// A number with about four significant digits: fixed for magnitudes in [1e-3, 1e5),
/// scientific otherwise.
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if !v.is_finite() {
        format!("{v}")
    } else if a == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// A tick label for `v` on an axis spanning `span`: the fewest decimals (at most the axis'
/// resolution allows) that show `v` exactly to a millionth of the span; `-0` printed as `0`;
/// scientific notation on axes spanning less than 1e-3 or more than 1e5.
pub(crate) fn tick(v: f64, span: f64) -> String {
    let span = span.abs();
    if !(v.is_finite() && span.is_finite() && span > 0.0) {
        return format!("{v}");
    }
    if v.abs() < 1e-9 * span {
        return "0".into();
    }
    if !(1e-3..=1e5).contains(&span) {
        return format!("{v:.2e}");
    }
    let tol = 1e-6 * span;
    let max_dec = ((-(span / 20.0).log10()).ceil().max(0.0) as usize + 2).min(9);
    for dec in 0..=max_dec {
        let scale = 10f64.powi(dec as i32);
        if (v - (v * scale).round() / scale).abs() < tol {
            return format!("{v:.dec$}");
        }
    }
    format!("{v:.max_dec$}")
}

/// `task — status, N iterations, cost C`: the headline of every figure.
pub(crate) fn headline(sol: &SolutionFile) -> String {
    let mut out = format!("{} — {}", sol.task, sol.solver.status);
    if let Some(it) = sol.solver.iterations {
        out.push_str(&format!(", {it} iterations"));
    }
    if let Some(c) = sol.solver.cost {
        out.push_str(&format!(", cost {}", num(c)));
    }
    out
}

/// A file-name-safe version of a task name (ASCII letters, digits, `-` and `_`).
pub(crate) fn slug(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "task".into() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(num(123.4), "123.4");
        assert_eq!(num(0.004), "0.004000");
        assert_eq!(num(1e-10), "1.000e-10");
        assert_eq!(num(0.0), "0");
    }

    #[test]
    fn ticks_use_the_fewest_decimals_and_no_negative_zero() {
        assert_eq!(tick(0.4, 1.2), "0.4");
        assert_eq!(tick(-0.0, 1.2), "0");
        assert_eq!(tick(-1e-17, 1.2), "0");
        assert_eq!(tick(150.0, 160.0), "150");
        assert_eq!(tick(2.5, 7.0), "2.5");
        assert_eq!(tick(2e-9, 1e-8), "2.00e-9");
    }

    #[test]
    fn escaping_removes_markup() {
        assert_eq!(
            escape_html("<a href='x'>&"),
            "&lt;a href=&#39;x&#39;&gt;&amp;"
        );
        assert!(!json_for_script("\"</script>\"").contains('<'));
        assert_eq!(slug("Back Flip/2"), "back_flip_2");
    }
}
