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
    fn escaping_removes_markup() {
        assert_eq!(
            escape_html("<a href='x'>&"),
            "&lt;a href=&#39;x&#39;&gt;&amp;"
        );
        assert!(!json_for_script("\"</script>\"").contains('<'));
        assert_eq!(slug("Back Flip/2"), "back_flip_2");
    }
}
