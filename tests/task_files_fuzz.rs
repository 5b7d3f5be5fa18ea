//! The front door of task files under arbitrary and mutated input: parsing, building the
//! task, transcribing it and a few solver iterations never panic and never hang (every
//! input is either refused with an error or solved within its iteration limit).

use hopper::ocp::HopperNlp;
use hopper::ocp::task_file::{parse, to_toml};
use hopper::ocp::tasks::definition;
use hopper::solver::ipm::{IpmOptions, IpmSolver};
use proptest::prelude::*;

/// Largest task the property test transcribes and solves (larger valid ones are only
/// parsed and built, to keep the test fast).
const MAX_SOLVED_KNOTS: usize = 120;

/// Everything a user's file goes through before the solver's own loop.
fn front_door(text: &str) {
    let Ok(def) = parse(text, "fuzz.toml") else {
        return;
    };
    let Ok(task) = def.task() else {
        return;
    };
    if task.num_knots() > MAX_SOLVED_KNOTS {
        return;
    }
    let Ok(nlp) = HopperNlp::new(task) else {
        return;
    };
    let options = IpmOptions {
        max_iter: 3,
        ..IpmOptions::default()
    };
    let Ok(mut solver) = IpmSolver::<hopper::solver::ipm::kkt::SparseLdl>::new(&nlp, options)
    else {
        return;
    };
    let _ = solver.solve(&nlp, None, None);
}

/// A small valid file to mutate: every section present.
fn seed_text() -> String {
    let mut def = definition("vertical-hop").expect("built in");
    def.phases[0].knots = 4;
    def.phases[1].knots = 4;
    def.phases[2].knots = 3;
    def.options.friction = Some(0.8);
    def.options.unilateral = true;
    def.options.torque_limit = Some([50.0, 50.0]);
    def.options.knee_range = Some([0.5, 2.5]);
    to_toml(&def)
}

/// Values for `key = value` lines: odd numbers, other types, other names.
const VALUES: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "0.0",
    "1e-300",
    "2",
    "0.5",
    "-0.5",
    "99999999999999999999",
    "18446744073709551615",
    "4000000",
    "\"flight\"",
    "\"stance\"",
    "\"knee\"",
    "\"seed\"",
    "\"hermite-simpson\"",
    "true",
    "false",
    "[]",
    "[1, 2]",
    "[0, 0]",
    "[-1, 1]",
    "[2, 1]",
    "[0, 0, 0, 0, 0, 0, 0, 0]",
    "[0, 0.5, 0, 0, 0, 0, 0, 0]",
    "{}",
    "\"\"",
    "\"x\"",
];

/// Structural replacements: headers, keys, stray syntax.
const STRUCTURE: &[&str] = &[
    "[[phase]]",
    "[model]",
    "[options]",
    "=",
    "\n",
    "#",
    "\"",
    "'",
    "mode = \"flight\"",
    "knots = 1",
    "goal = false",
    "zero_controls = true",
    "x_init = [0, 0.5, 0, 0, 0, 0, 0, 0]",
];

/// Replacement `t` of [`Mutation::Replace`]: a value or a piece of structure.
fn token(t: usize) -> &'static str {
    VALUES
        .get(t)
        .copied()
        .unwrap_or_else(|| STRUCTURE[(t - VALUES.len()) % STRUCTURE.len()])
}

#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the token at a byte position (rounded to a char boundary) by [`token`]`(t)`.
    Replace(usize, usize),
    /// Delete a range of bytes.
    Delete(usize, usize),
    /// Duplicate a line.
    DuplicateLine(usize),
    /// Insert an arbitrary character.
    Insert(usize, char),
    /// Replace the value of the i-th `key = value` line by one of `VALUES`.
    Value(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => (any::<usize>(), 0..VALUES.len()).prop_map(|(l, t)| Mutation::Value(l, t)),
        1 => (any::<usize>(), 0..VALUES.len() + STRUCTURE.len())
            .prop_map(|(p, t)| Mutation::Replace(p, t)),
        1 => (any::<usize>(), 1usize..40).prop_map(|(p, n)| Mutation::Delete(p, n)),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (any::<usize>(), any::<char>()).prop_map(|(p, c)| Mutation::Insert(p, c)),
    ]
}

fn boundary(text: &str, at: usize) -> usize {
    let mut i = at % (text.len() + 1);
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(text: &mut String, m: &Mutation) {
    match *m {
        Mutation::Replace(p, t) => {
            let start = boundary(text, p);
            let end = text[start..]
                .find(|c: char| c.is_whitespace() || c == ',' || c == ']')
                .map_or(text.len(), |e| start + e.max(1).min(text.len() - start));
            let end = boundary(text, end.max(start));
            text.replace_range(start..end, token(t));
        }
        Mutation::Delete(p, n) => {
            let start = boundary(text, p);
            let end = boundary(text, (start + n).min(text.len()));
            text.replace_range(start..end.max(start), "");
        }
        Mutation::DuplicateLine(p) => {
            let lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let i = p % lines.len();
                let mut out = lines[..=i].join("\n");
                out.push('\n');
                out.push_str(&lines[i..].join("\n"));
                *text = out;
            }
        }
        Mutation::Value(l, t) => {
            let mut lines: Vec<String> = text.lines().map(String::from).collect();
            let keyed: Vec<usize> = (0..lines.len())
                .filter(|&i| !lines[i].starts_with('#') && lines[i].contains('='))
                .collect();
            if !keyed.is_empty() {
                let i = keyed[l % keyed.len()];
                let key = lines[i].split('=').next().unwrap_or("").to_string();
                lines[i] = format!("{key}= {}", VALUES[t]);
                *text = lines.join("\n");
            }
        }
        Mutation::Insert(p, c) => {
            let at = boundary(text, p);
            text.insert(at, c);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn task_files_with_odd_values_never_panic(
        edits in proptest::collection::vec((any::<usize>(), 0..VALUES.len()), 1..4)
    ) {
        let mut text = seed_text();
        for &(line, value) in &edits {
            apply(&mut text, &Mutation::Value(line, value));
        }
        front_door(&text);
    }

    #[test]
    fn mutated_task_files_never_panic(mutations in proptest::collection::vec(mutation(), 1..4)) {
        let mut text = seed_text();
        for m in &mutations {
            apply(&mut text, m);
        }
        front_door(&text);
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,400}") {
        front_door(&text);
    }
}

#[test]
fn the_seed_file_itself_solves() {
    let def = parse(&seed_text(), "seed.toml").expect("valid");
    assert_eq!(def.num_knots(), 11);
    front_door(&seed_text());
}
