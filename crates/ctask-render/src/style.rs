//! Colours, fonts and sizes shared by every picture, so that one plan looks the same in
//! every view and the plots match the plan views.

use plotters::style::RGBColor;

/// Colours that stay apart for readers with the common colour-vision deficiencies (the
/// Okabe–Ito palette), in the order series and actions are listed.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

/// The `i`-th colour: the palette, then the palette darkened, then again from the start.
pub fn colour(i: usize) -> RGBColor {
    let RGBColor(r, g, b) = PALETTE[i % PALETTE.len()];
    if (i / PALETTE.len()) & 1 == 0 {
        RGBColor(r, g, b)
    } else {
        let dark = |c: u8| (f64::from(c) * 0.55) as u8;
        RGBColor(dark(r), dark(g), dark(b))
    }
}

pub const FONT: &str = "sans-serif";

/// Failed and unsolved attempts, in every picture.
pub const FAILED: RGBColor = RGBColor(200, 30, 30);
pub const FIXED: RGBColor = RGBColor(150, 150, 150);
pub const SURFACE: RGBColor = RGBColor(196, 160, 110);
pub const REGION: RGBColor = RGBColor(86, 180, 233);
pub const MOVABLE: RGBColor = RGBColor(213, 94, 0);
pub const ROBOT_START: RGBColor = RGBColor(86, 180, 233);
pub const ROBOT_END: RGBColor = RGBColor(0, 114, 178);
pub const BASE_PATH: RGBColor = RGBColor(40, 40, 40);
pub const TOOL_PATH: RGBColor = RGBColor(0, 158, 115);
pub const GRASP: RGBColor = RGBColor(204, 121, 167);
pub const PLACE: RGBColor = RGBColor(230, 159, 0);
