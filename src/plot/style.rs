//! Colours, line widths and font sizes shared by every figure and animation.

use plotters::style::RGBColor;

/// Tableau-10 blue: x, solver curves.
pub(crate) const BLUE: RGBColor = RGBColor(31, 119, 180);
/// Tableau-10 orange: y, contact force arrow.
pub(crate) const ORANGE: RGBColor = RGBColor(255, 127, 14);
/// Tableau-10 green: θ1.
pub(crate) const GREEN: RGBColor = RGBColor(44, 160, 44);
/// Tableau-10 red: λx.
pub(crate) const RED: RGBColor = RGBColor(214, 39, 40);
/// Tableau-10 purple: θ2.
pub(crate) const PURPLE: RGBColor = RGBColor(148, 103, 189);
/// Tableau-10 brown: τ1.
pub(crate) const BROWN: RGBColor = RGBColor(140, 86, 75);
/// Tableau-10 cyan: λy.
pub(crate) const CYAN: RGBColor = RGBColor(23, 190, 207);
/// Tableau-10 pink: τ2.
pub(crate) const PINK: RGBColor = RGBColor(227, 119, 194);
/// Dark grey: text, ground, joints.
pub(crate) const INK: RGBColor = RGBColor(40, 40, 40);
/// Light grey: centre-of-mass trace of the whole motion.
pub(crate) const FAINT: RGBColor = RGBColor(190, 190, 190);
/// Link 1 (lower, with the foot) in the animations.
pub(crate) const LINK1: RGBColor = RGBColor(31, 119, 180);
/// Link 2 (upper) in the animations.
pub(crate) const LINK2: RGBColor = RGBColor(148, 103, 189);
/// The ground's material in the animations (the player's CSS uses the same `#e8e2d6`).
pub(crate) const GROUND: RGBColor = RGBColor(232, 226, 214);
/// Hatching of the ground in the GIF.
pub(crate) const HATCH: RGBColor = RGBColor(200, 190, 170);

/// Opacity of the stance shading.
pub(crate) const STANCE_ALPHA: f64 = 0.10;
/// Stroke width of data curves, px.
pub(crate) const CURVE_WIDTH: u32 = 2;
/// Stroke width of a wide translucent curve under a dashed one, px.
pub(crate) const WIDE_WIDTH: u32 = 6;
/// Opacity of a wide translucent curve.
pub(crate) const WIDE_ALPHA: f64 = 0.35;
/// Dash and gap length of reference / simulator curves, px.
pub(crate) const DASH: (u32, u32) = (7, 5);

/// Font size of a figure's title, px.
pub(crate) const TITLE_SIZE: u32 = 22;
/// Font size of panel captions and axis descriptions, px.
pub(crate) const LABEL_SIZE: u32 = 16;
/// Font size of tick labels and legends, px.
pub(crate) const TICK_SIZE: u32 = 14;
