//! Task files (PROBLEM.md §8): TOML to a [`TaskDefinition`] and back.
//!
//! Every error names the file, the line and column, the field and the reason
//! ([`TaskFileError`]). Two placements of three keys are accepted, because §8's own example
//! writes them where TOML puts them into a table: `x_init` at the top level or inside
//! `[model]`, `goal` and `zero_controls` at the top level or inside `[options]` (giving one
//! twice is an error). [`to_toml`] writes them at the top level.

use std::fmt::Write as _;
use std::ops::Range;

use serde::Deserialize;
use thiserror::Error;
use toml::Spanned;

use crate::model::{Actuation, Mode, Params, State};
use crate::ocp::definition::TaskDefinition;
use crate::ocp::schedule::Phase;
use crate::ocp::tasks::standing_state;
use crate::ocp::{OcpError, Scheme, TaskOptions, Weights};

/// The `format` a task file must declare.
pub const FORMAT: &str = "hopper-task/1";

/// A task file that cannot be used: where (line and column, 1-based, of the offending
/// value) and why. Displays as `FILE:LINE:COLUMN: FIELD: REASON`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{origin}:{line}:{column}: {field}: {reason}")]
pub struct TaskFileError {
    /// The file (as given to [`parse`]).
    pub origin: String,
    /// Line, 1-based.
    pub line: usize,
    /// Column (in characters), 1-based.
    pub column: usize,
    /// The field (`phase[1].knots`, `options.friction`, …), or `file` for the file as a whole.
    pub field: String,
    /// Why.
    pub reason: String,
}

type Num = Option<Spanned<f64>>;
type Array = Option<Spanned<Vec<f64>>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDoc {
    format: Spanned<String>,
    name: Spanned<String>,
    #[serde(default)]
    description: Option<String>,
    #[serde(default)]
    x_init: Array,
    #[serde(default)]
    goal: Option<Spanned<bool>>,
    #[serde(default)]
    zero_controls: Option<Spanned<bool>>,
    #[serde(default)]
    model: Option<ModelDoc>,
    phase: Spanned<Vec<Spanned<PhaseDoc>>>,
    #[serde(default)]
    weights: Option<WeightsDoc>,
    #[serde(default)]
    options: Option<OptionsDoc>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ModelDoc {
    #[serde(default)]
    m1: Num,
    #[serde(default)]
    m2: Num,
    #[serde(default)]
    l1: Num,
    #[serde(default)]
    l2: Num,
    #[serde(default, rename = "I1")]
    i1: Num,
    #[serde(default, rename = "I2")]
    i2: Num,
    #[serde(default)]
    g: Num,
    #[serde(default)]
    h: Num,
    #[serde(default)]
    actuation: Option<Actuation>,
    #[serde(default)]
    scheme: Option<Scheme>,
    #[serde(default)]
    x_init: Array,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PhaseDoc {
    mode: Spanned<Mode>,
    knots: Spanned<usize>,
    #[serde(default)]
    apex: Num,
    #[serde(default)]
    distance: Num,
    #[serde(default)]
    rotation: Num,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct WeightsDoc {
    #[serde(default, rename = "Q")]
    q: Array,
    #[serde(default, rename = "R")]
    r: Array,
    #[serde(default, rename = "QN")]
    qn: Array,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct OptionsDoc {
    #[serde(default)]
    unilateral: Option<bool>,
    #[serde(default)]
    friction: Num,
    #[serde(default)]
    foot_clearance: Option<bool>,
    #[serde(default)]
    torque_limit: Array,
    #[serde(default)]
    knee_range: Array,
    #[serde(default)]
    goal: Option<Spanned<bool>>,
    #[serde(default)]
    zero_controls: Option<Spanned<bool>>,
}

/// Where the fields of one file sit, for the errors found after parsing.
struct Locator<'a> {
    origin: &'a str,
    text: &'a str,
    spans: Vec<(String, Range<usize>)>,
}

impl Locator<'_> {
    fn error(&self, span: Range<usize>, field: &str, reason: impl Into<String>) -> TaskFileError {
        let (line, column) = line_column(self.text, span.start);
        TaskFileError {
            origin: self.origin.to_string(),
            line,
            column,
            field: field.to_string(),
            reason: reason.into(),
        }
    }

    fn note(&mut self, field: &str, span: Range<usize>) {
        self.spans.push((field.to_string(), span));
    }

    /// The error for `field` at its recorded span, or at the closest recorded parent
    /// (`phase[1]` for `phase[1].knots`), or at the start of the file.
    fn at_field(&self, field: &str, reason: impl Into<String>) -> TaskFileError {
        let mut key = field;
        loop {
            if let Some((_, span)) = self.spans.iter().find(|(f, _)| f == key) {
                return self.error(span.clone(), field, reason);
            }
            match key.rfind(['.', '[']) {
                Some(i) => key = &key[..i],
                None => return self.error(0..0, field, reason),
            }
        }
    }
}

/// 1-based line and column (in characters) of byte `offset` in `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// Parses a task file. `origin` names it in errors (its path, or `<stdin>`).
///
/// # Errors
/// [`TaskFileError`] for a TOML syntax error, an unknown field, a wrong type, a missing
/// `format`, `name` or `phase`, and every invalid value [`TaskDefinition::validate`]
/// finds (non-finite or out-of-domain parameters, a schedule that starts in flight or has
/// an empty phase, a goal after a last flight, an x_init off the ground, bad options, more
/// knots than memory allows).
pub fn parse(text: &str, origin: &str) -> Result<TaskDefinition, TaskFileError> {
    let mut loc = Locator {
        origin,
        text,
        spans: Vec::new(),
    };
    let doc: FileDoc = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let field = field_at(text, &span);
        loc.error(span, &field, e.message().trim_end().to_string())
    })?;
    if doc.format.get_ref() != FORMAT {
        return Err(loc.error(
            doc.format.span(),
            "format",
            format!(
                "expected \"{FORMAT}\", got \"{}\"",
                doc.format.get_ref().escape_debug()
            ),
        ));
    }
    loc.note("name", doc.name.span());
    let model = doc.model.unwrap_or_default();
    let params = model_params(&model, &mut loc)?;
    let x_init = pick(&loc, "x_init", doc.x_init, model.x_init, "model.x_init")?
        .map(|v| fixed::<8>(&mut loc, "x_init", v))
        .transpose()?
        .map_or_else(standing_state, State::from);
    let last_phase = doc.phase.get_ref().last().map(Spanned::span);
    let phases = phases(doc.phase, &mut loc)?;
    let weights = weights(doc.weights.unwrap_or_default(), &mut loc)?;
    let mut options_doc = doc.options.unwrap_or_default();
    let goal = pick(
        &loc,
        "goal",
        doc.goal,
        options_doc.goal.take(),
        "options.goal",
    )?;
    let zero_controls = pick(
        &loc,
        "zero_controls",
        doc.zero_controls,
        options_doc.zero_controls.take(),
        "options.zero_controls",
    )?;
    let options = options(options_doc, &mut loc)?;
    for (field, value) in [("goal", &goal), ("zero_controls", &zero_controls)] {
        if let Some(v) = value {
            loc.note(field, v.span());
        }
    }
    if let (None, Some(span)) = (&goal, last_phase) {
        // A goal the file does not mention is about its last phase.
        loc.note("goal", span);
    }
    let def = TaskDefinition {
        name: doc.name.into_inner(),
        description: doc.description.unwrap_or_default(),
        params,
        actuation: model.actuation.unwrap_or_default(),
        scheme: model.scheme.unwrap_or_default(),
        x_init,
        phases,
        weights,
        options,
        goal: goal.is_none_or(|g| *g.get_ref()),
        zero_controls: zero_controls.is_some_and(|z| *z.get_ref()),
    };
    def.validate().map_err(|e| match e {
        OcpError::InvalidTask { field, reason } => loc.at_field(&field, reason),
        other => loc.error(0..0, "file", other.to_string()),
    })?;
    Ok(def)
}

/// The key whose value starts at `span` (for a serde error), qualified by the table it is
/// in (`model.mass`, `phase[1].apx`), or `file`.
fn field_at(text: &str, span: &Range<usize>) -> String {
    let start = span.start.min(text.len());
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line = text[line_start..].split('\n').next().unwrap_or("");
    let key = line.split('=').next().unwrap_or("").trim();
    if key.is_empty() || key.starts_with('[') || key.contains(char::is_whitespace) {
        return "file".into();
    }
    // The last table header above the key, and for an array of tables its index.
    let above: Vec<&str> = text[..line_start].lines().map(str::trim).collect();
    let header = above.iter().rposition(|l| l.starts_with('['));
    let Some(h) = header else {
        return key.to_string();
    };
    let head = above[h].split('#').next().unwrap_or("").trim();
    if let Some(name) = head.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
        let name = name.trim();
        let index = above[..h]
            .iter()
            .filter(|l| l.split('#').next().unwrap_or("").trim() == head)
            .count();
        format!("{name}[{index}].{key}")
    } else if let Some(name) = head.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
        format!("{}.{key}", name.trim())
    } else {
        key.to_string()
    }
}

/// One of two placements of a key (PROBLEM.md §8 writes some inside a table); both is an
/// error.
fn pick<T>(
    loc: &Locator<'_>,
    field: &str,
    top: Option<Spanned<T>>,
    nested: Option<Spanned<T>>,
    nested_field: &str,
) -> Result<Option<Spanned<T>>, TaskFileError> {
    match (top, nested) {
        (Some(_), Some(n)) => Err(loc.error(
            n.span(),
            nested_field,
            format!(
                "`{field}` is given twice (at the top level and as `{nested_field}`); keep one"
            ),
        )),
        (t, n) => Ok(t.or(n)),
    }
}

/// An array of exactly `N` finite numbers.
fn fixed<const N: usize>(
    loc: &mut Locator<'_>,
    field: &str,
    value: Spanned<Vec<f64>>,
) -> Result<[f64; N], TaskFileError> {
    loc.note(field, value.span());
    let span = value.span();
    let v = value.into_inner();
    let array: [f64; N] = v.as_slice().try_into().map_err(|_| {
        loc.error(
            span.clone(),
            field,
            format!("expected {N} numbers, got {}", v.len()),
        )
    })?;
    if let Some((i, x)) = array.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(loc.error(span, field, format!("element {i} is not finite ({x})")));
    }
    Ok(array)
}

fn model_params(model: &ModelDoc, loc: &mut Locator<'_>) -> Result<Params, TaskFileError> {
    let mut p = Params::default();
    let fields: [(&str, &Num, &mut f64, bool); 8] = [
        ("m1", &model.m1, &mut p.m1, true),
        ("m2", &model.m2, &mut p.m2, true),
        ("l1", &model.l1, &mut p.l1, true),
        ("l2", &model.l2, &mut p.l2, true),
        ("I1", &model.i1, &mut p.i1, true),
        ("I2", &model.i2, &mut p.i2, true),
        ("g", &model.g, &mut p.g, false),
        ("h", &model.h, &mut p.h, true),
    ];
    for (name, value, slot, positive) in fields {
        let Some(value) = value else { continue };
        let field = format!("model.{name}");
        let v = *value.get_ref();
        if !v.is_finite() || v < 0.0 || (positive && v == 0.0) {
            let need = if positive { "> 0" } else { "≥ 0" };
            return Err(loc.error(
                value.span(),
                &field,
                format!("must be finite and {need}, got {v}"),
            ));
        }
        loc.note(&field, value.span());
        *slot = v;
    }
    Ok(p)
}

fn phases(
    docs: Spanned<Vec<Spanned<PhaseDoc>>>,
    loc: &mut Locator<'_>,
) -> Result<Vec<Phase>, TaskFileError> {
    loc.note("phase", docs.span());
    let mut phases = Vec::with_capacity(docs.get_ref().len());
    for (i, doc) in docs.into_inner().into_iter().enumerate() {
        let field = format!("phase[{i}]");
        loc.note(&field, doc.span());
        let doc = doc.into_inner();
        loc.note(&format!("{field}.knots"), doc.knots.span());
        let mode = *doc.mode.get_ref();
        let mut motion = [0.0; 3];
        for (slot, (name, value)) in motion.iter_mut().zip([
            ("apex", &doc.apex),
            ("distance", &doc.distance),
            ("rotation", &doc.rotation),
        ]) {
            let Some(value) = value else { continue };
            let sub = format!("{field}.{name}");
            if mode == Mode::Stance {
                return Err(loc.error(
                    value.span(),
                    &sub,
                    format!("`{name}` belongs to a flight phase; this one is a stance phase"),
                ));
            }
            if !value.get_ref().is_finite() {
                return Err(loc.error(value.span(), &sub, "must be finite"));
            }
            *slot = *value.get_ref();
        }
        if *doc.knots.get_ref() == 0 {
            return Err(loc.error(
                doc.knots.span(),
                &format!("{field}.knots"),
                "a phase needs at least 1 knot",
            ));
        }
        phases.push(Phase {
            mode,
            knots: *doc.knots.get_ref(),
            apex: motion[0],
            distance: motion[1],
            rotation: motion[2],
        });
    }
    Ok(phases)
}

fn weights(doc: WeightsDoc, loc: &mut Locator<'_>) -> Result<Weights, TaskFileError> {
    let mut w = Weights::default();
    if let Some(q) = doc.q {
        w.q = fixed::<8>(loc, "weights.Q", q)?;
    }
    if let Some(r) = doc.r {
        w.r = fixed::<2>(loc, "weights.R", r)?;
    }
    if let Some(qn) = doc.qn {
        w.qn = fixed::<8>(loc, "weights.QN", qn)?;
    }
    Ok(w)
}

fn options(doc: OptionsDoc, loc: &mut Locator<'_>) -> Result<TaskOptions, TaskFileError> {
    if let Some(f) = &doc.friction {
        loc.note("options.friction", f.span());
    }
    Ok(TaskOptions {
        unilateral: doc.unilateral.unwrap_or(false),
        friction: doc.friction.map(Spanned::into_inner),
        foot_clearance: doc.foot_clearance.unwrap_or(false),
        torque_limit: doc
            .torque_limit
            .map(|v| fixed::<2>(loc, "options.torque_limit", v))
            .transpose()?,
        knee_range: doc
            .knee_range
            .map(|v| fixed::<2>(loc, "options.knee_range", v))
            .transpose()?,
    })
}

/// A number as TOML writes it, exactly (Rust's shortest round-trip form).
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn nums(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|&x| num(x)).collect();
    format!("[{}]", items.join(", "))
}

fn quoted(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The definition as a task file: every field written out, with units; [`parse`] reads it
/// back to an equal definition (numbers are written in their shortest exact form).
pub fn to_toml(def: &TaskDefinition) -> String {
    let mut s = String::new();
    let mut line = |text: String| {
        s.push_str(&text);
        s.push('\n');
    };
    let p = &def.params;
    line(format!("format = {}", quoted(FORMAT)));
    line(format!("name = {}", quoted(&def.name)));
    line(format!("description = {}", quoted(&def.description)));
    line(
        "# [x, y, θ1, θ2, ẋ, ẏ, θ̇1, θ̇2]: link 1's centre (m), the absolute link angles (rad)"
            .into(),
    );
    line(format!("x_init = {}", nums(def.x_init.as_slice())));
    line(
        "# a goal at the last knot: the last pose, under PROBLEM.md §4's reduced-goal rule".into(),
    );
    line(format!("goal = {}", def.goal));
    line("# u = 0 at every step (the pure-dynamics check)".into());
    line(format!("zero_controls = {}", def.zero_controls));
    line(String::new());
    line(
        "# masses (kg), lengths (m), inertias about each link's centre (kg·m²), gravity (m/s²),"
            .into(),
    );
    line("# time step (s); actuation \"seed\" or \"knee\"; scheme \"implicit-euler\" or \"hermite-simpson\"".into());
    line("[model]".into());
    for (name, v) in [
        ("m1", p.m1),
        ("m2", p.m2),
        ("l1", p.l1),
        ("l2", p.l2),
        ("I1", p.i1),
        ("I2", p.i2),
        ("g", p.g),
        ("h", p.h),
    ] {
        line(format!("{name} = {}", num(v)));
    }
    line(format!("actuation = {}", quoted(def.actuation.name())));
    line(format!("scheme = {}", quoted(def.scheme.name())));
    for (i, phase) in def.phases.iter().enumerate() {
        line(String::new());
        if i == 0 {
            line(
                "# phases in order; a flight's apex (m), distance along x (m) and rotation (rad)"
                    .into(),
            );
        }
        line("[[phase]]".into());
        line(format!("mode = {}", quoted(phase.mode.as_str())));
        line(format!("knots = {}", phase.knots));
        if phase.mode == Mode::Flight {
            line(format!("apex = {}", num(phase.apex)));
            line(format!("distance = {}", num(phase.distance)));
            line(format!("rotation = {}", num(phase.rotation)));
        }
    }
    let w = &def.weights;
    line(String::new());
    line(
        "# diagonals of the running state weight Q, the control weight R, the final weight QN"
            .into(),
    );
    line("[weights]".into());
    line(format!("Q = {}", nums(&w.q)));
    line(format!("R = {}", nums(&w.r)));
    line(format!("QN = {}", nums(&w.qn)));
    let o = &def.options;
    line(String::new());
    line("# PROBLEM.md §6: friction μ, torque limits (N·m), knee range θ1 − θ2 (rad); a key left out is off".into());
    line("[options]".into());
    line(format!("unilateral = {}", o.unilateral));
    line(match o.friction {
        Some(mu) => format!("friction = {}", num(mu)),
        None => "# friction = 0.8".into(),
    });
    line(format!("foot_clearance = {}", o.foot_clearance));
    line(match o.torque_limit {
        Some(t) => format!("torque_limit = {}", nums(&t)),
        None => "# torque_limit = [50.0, 50.0]".into(),
    });
    line(match o.knee_range {
        Some(r) => format!("knee_range = {}", nums(&r)),
        None => "# knee_range = [0.0, 3.0]".into(),
    });
    s
}

/// A task named on a command line that cannot be had.
#[derive(Debug, Error)]
pub enum TaskSourceError {
    /// The task file cannot be read.
    #[error("{path}: cannot read the task file: {source}")]
    Read {
        /// The path.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The task file is invalid.
    #[error(transparent)]
    File(#[from] TaskFileError),
    /// Neither a built-in task nor a `.toml` file.
    #[error(
        "unknown task `{0}`: `hopper task list` lists the built-in ones; a task file's name ends in .toml"
    )]
    Unknown(String),
}

/// Reads and parses the task file at `path`.
///
/// # Errors
/// [`TaskSourceError::Read`] if it cannot be read, [`TaskSourceError::File`] if it is
/// invalid.
pub fn read(path: &std::path::Path) -> Result<TaskDefinition, TaskSourceError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| TaskSourceError::Read {
        path: origin.clone(),
        source,
    })?;
    Ok(parse(&text, &origin)?)
}

/// The task `spec` names: a task file if it ends in `.toml`, a built-in task otherwise.
///
/// # Errors
/// As [`read`], or [`TaskSourceError::Unknown`] for an unknown built-in name.
pub fn resolve(spec: &str) -> Result<TaskDefinition, TaskSourceError> {
    if spec.ends_with(".toml") {
        read(std::path::Path::new(spec))
    } else {
        crate::ocp::tasks::definition(spec).ok_or_else(|| TaskSourceError::Unknown(spec.into()))
    }
}
