//! The trajectory as CSV: one row per knot with `t, mode, x, y, theta1, theta2, vx, vy,
//! omega1, omega2, tau1, tau2, lambda_x, lambda_y` (s, m, rad, m/s, rad/s, N·m, N). A knot's
//! row carries the controls and force of the step that leaves it; the last knot has none.

use std::fmt::Write as _;
use std::path::Path;

use crate::io::{IoError, SolutionFile, write_text};

/// The CSV header line.
pub const CSV_HEADER: &str =
    "t,mode,x,y,theta1,theta2,vx,vy,omega1,omega2,tau1,tau2,lambda_x,lambda_y";

/// Renders the trajectory of `file` as CSV text.
pub fn trajectory_csv(file: &SolutionFile) -> String {
    let mut out = String::with_capacity(160 * (file.x.len() + 1));
    out.push_str(CSV_HEADER);
    out.push('\n');
    for (k, x) in file.x.iter().enumerate() {
        let _ = write!(out, "{},{}", file.time(k), file.modes[k].as_str());
        for v in x {
            let _ = write!(out, ",{v}");
        }
        match (file.u.get(k), file.lambda.get(k)) {
            (Some(u), Some(l)) => {
                let _ = write!(out, ",{},{},{},{}", u[0], u[1], l[0], l[1]);
            }
            _ => out.push_str(",,,,"),
        }
        out.push('\n');
    }
    out
}

/// Writes [`trajectory_csv`] to `path`.
pub fn write_trajectory_csv(file: &SolutionFile, path: &Path) -> Result<(), IoError> {
    write_text(path, &trajectory_csv(file))
}
