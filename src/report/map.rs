//! Particle maps: each particle drawn as a disc covering its share of the plane (no seams on any
//! packing), with axes in mm (or m), a scale bar, a colour bar for a continuous field, labels and
//! marks; the colours of failure modes and a perceptual diverging scale for stresses.

use super::canvas::{Canvas, Rgb};
use super::plot::{fmt_tick, nice_step};
use crate::failure::FailureMode;
use crate::math::Vector;

/// Colour of a failure mode: intact light grey, tensile red, shear blue, pre-existing black.
pub fn mode_colour(m: FailureMode) -> Rgb {
    match m {
        FailureMode::Intact => [205, 205, 205],
        FailureMode::Tensile => [215, 30, 30],
        FailureMode::Shear => [30, 80, 220],
        FailureMode::PreExisting => [20, 20, 20],
    }
}

/// Colour of material `id`: a qualitative palette of eight (Okabe & Ito 2008, colour-blind
/// safe), repeating after eight.
pub fn material_colour(id: u16) -> Rgb {
    const PALETTE: [Rgb; 8] = [
        [150, 150, 150],
        [0, 114, 178],
        [230, 159, 0],
        [0, 158, 115],
        [204, 121, 167],
        [86, 180, 233],
        [213, 94, 0],
        [240, 228, 66],
    ];
    PALETTE[id as usize % PALETTE.len()]
}

/// The "cool–warm" diverging colour map of Moreland (2009, *Diverging color maps for scientific
/// visualization*), perceptually ordered with a neutral grey centre, for t ∈ \[−1, 1\]
/// (−1 blue: compression; +1 red: tension). Linear interpolation between nine of its samples.
pub fn diverging(t: f64) -> Rgb {
    const TABLE: [[f64; 3]; 9] = [
        [59.0, 76.0, 192.0],
        [98.0, 130.0, 234.0],
        [141.0, 176.0, 254.0],
        [184.0, 208.0, 249.0],
        [221.0, 221.0, 221.0],
        [245.0, 196.0, 173.0],
        [244.0, 154.0, 123.0],
        [222.0, 96.0, 77.0],
        [180.0, 4.0, 38.0],
    ];
    let u = (t.clamp(-1.0, 1.0) + 1.0) * 0.5 * 8.0;
    let k = (u.floor() as usize).min(7);
    let s = u - k as f64;
    let c = |i: usize| (TABLE[k][i] + (TABLE[k + 1][i] - TABLE[k][i]) * s).round() as u8;
    [c(0), c(1), c(2)]
}

/// The window and scale of a particle map.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct MapView {
    /// Lower-left corner of the window \[m\].
    pub lo: Vector,
    /// Upper-right corner of the window \[m\].
    pub hi: Vector,
    /// Width of the map area in pixels (the height follows the window's aspect ratio).
    pub width_px: usize,
    /// Particle spacing \[m\]: each particle is drawn as a disc of radius 0.72 Δx (which covers
    /// the plane on a square, hexagonal or jittered packing).
    pub dx: f64,
}

/// A continuous field's colour bar: the colour map over t ∈ \[−1, 1\] and what ±1 are.
#[derive(Clone, Debug)]
pub struct ColourBar {
    /// The colour of t ∈ \[−1, 1\].
    pub colour: fn(f64) -> Rgb,
    /// The value at t = 1 (and −value at t = −1), in the unit of `label`.
    pub scale: f64,
    /// The field and its unit, e.g. `σ_max MPa`.
    pub label: String,
}

/// What a particle map shows besides the particles.
#[derive(Clone, Debug, Default)]
pub struct Decorations {
    /// Legend entries (colour, text) under the map.
    pub legend: Vec<(Rgb, String)>,
    /// A colour bar on the right.
    pub colour_bar: Option<ColourBar>,
    /// Text placed at points \[m\] (crack numbers).
    pub labels: Vec<(Vector, String)>,
    /// Points marked with a cross \[m\] (flaw tips).
    pub marks: Vec<Vector>,
}

/// Axis unit for a window of size `extent` \[m\]: mm below 2 m, else m.
fn unit(extent: f64) -> (f64, &'static str) {
    if extent < 2.0 {
        (1e3, "mm")
    } else {
        (1.0, "m")
    }
}

/// A particle map of `positions` in the window of `view`, coloured by `colour(i)`, with a title,
/// axes with ticks in mm (or m), a scale bar, and the decorations.
pub fn particle_map(
    positions: &[Vector],
    view: &MapView,
    title: &str,
    deco: &Decorations,
    colour: impl Fn(usize) -> Rgb,
) -> Canvas {
    let MapView {
        lo,
        hi,
        width_px,
        dx,
    } = *view;
    let (left, top, bottom) = (64i64, 30i64, 40i64);
    let right = if deco.colour_bar.is_some() { 96 } else { 16 };
    let legend_h = if deco.legend.is_empty() {
        0
    } else {
        20 * deco.legend.len() as i64 + 6
    };
    let plot_w = width_px as i64;
    let scale = plot_w as f64 / (hi.x - lo.x);
    let plot_h = ((hi.y - lo.y) * scale).ceil() as i64;
    let (w, h) = (left + plot_w + right, top + plot_h + bottom + legend_h + 10);
    let mut c = Canvas::new(w as usize, h as usize);
    let black = [0, 0, 0];
    let ts = if Canvas::text_width(title, 2) <= w - 20 {
        2
    } else {
        1
    };
    c.text(10, 8, title, ts, black);
    let to_px = |p: Vector| {
        (
            left + ((p.x - lo.x) * scale).round() as i64,
            top + ((hi.y - p.y) * scale).round() as i64,
        )
    };
    let radius = (0.72 * dx * scale).max(0.75);
    for (i, &p) in positions.iter().enumerate() {
        let (x, y) = to_px(p);
        c.disc(x, y, radius, colour(i));
    }
    // Axes with ticks in mm (or m), and a frame.
    let (u, name) = unit((hi - lo).max_element());
    let grey = [120, 120, 120];
    c.line(left, top + plot_h, left + plot_w, top + plot_h, 1, grey);
    c.line(left, top, left, top + plot_h, 1, grey);
    let step = nice_step((hi.x - lo.x) * u);
    let mut v = (lo.x * u / step).ceil() * step;
    while v <= hi.x * u + 1e-9 * step {
        let x = left + ((v / u - lo.x) * scale).round() as i64;
        c.line(x, top + plot_h, x, top + plot_h + 4, 1, black);
        let t = fmt_tick(v, step);
        c.text(
            x - Canvas::text_width(&t, 1) / 2,
            top + plot_h + 8,
            &t,
            1,
            black,
        );
        v += step;
    }
    let step = nice_step((hi.y - lo.y) * u);
    let mut v = (lo.y * u / step).ceil() * step;
    while v <= hi.y * u + 1e-9 * step {
        let y = top + ((hi.y - v / u) * scale).round() as i64;
        c.line(left - 4, y, left, y, 1, black);
        let t = fmt_tick(v, step);
        c.text(left - 8 - Canvas::text_width(&t, 1), y - 4, &t, 1, black);
        v += step;
    }
    let axis = format!("x, y in {name}");
    c.text(left, top + plot_h + 22, &axis, 1, black);
    scale_bar(&mut c, (left + plot_w, top + plot_h + 22), scale, u, name);
    for &m in &deco.marks {
        let (x, y) = to_px(m);
        c.line(x - 5, y - 5, x + 5, y + 5, 2, black);
        c.line(x - 5, y + 5, x + 5, y - 5, 2, black);
    }
    for (p, text) in &deco.labels {
        let (x, y) = to_px(*p);
        let tw = Canvas::text_width(text, 1);
        c.fill_rect(x - 2, y - 6, x + tw + 1, y + 5, [255, 255, 255]);
        c.text(x, y - 4, text, 1, black);
    }
    if let Some(bar) = &deco.colour_bar {
        colour_bar(&mut c, bar, (left + plot_w + 20, top), plot_h.min(300));
    }
    let y0 = top + plot_h + bottom + 6;
    for (k, (col, label)) in deco.legend.iter().enumerate() {
        let y = y0 + 20 * k as i64;
        c.fill_rect(10, y, 24, y + 14, *col);
        c.text(32, y + 3, label, 1, black);
    }
    c
}

/// A scale bar of a round length ending at `(x_end, y)`.
fn scale_bar(c: &mut Canvas, (x_end, y): (i64, i64), scale: f64, u: f64, name: &str) {
    // About a fifth of the map's width, rounded to 1, 2 or 5 × 10^k in the axis unit.
    let target = c.width() as f64 / 5.0 / scale * u;
    let mag = 10f64.powf(target.log10().floor());
    let len = [5.0, 2.0, 1.0]
        .into_iter()
        .map(|f| f * mag)
        .find(|&l| l <= target)
        .unwrap_or(mag);
    let px = (len / u * scale).round() as i64;
    let black = [0, 0, 0];
    c.fill_rect(x_end - px, y, x_end, y + 3, black);
    let t = format!("{} {name}", fmt_tick(len, len));
    c.text(
        x_end - px / 2 - Canvas::text_width(&t, 1) / 2,
        y + 7,
        &t,
        1,
        black,
    );
}

/// A vertical colour bar at `(x, y)`, `height` px, with ticks at −1, −½, 0, ½, 1 of its scale.
fn colour_bar(c: &mut Canvas, bar: &ColourBar, (x, y): (i64, i64), height: i64) {
    let black = [0, 0, 0];
    for k in 0..=height {
        let t = 1.0 - 2.0 * k as f64 / height as f64;
        c.fill_rect(x, y + k, x + 14, y + k, (bar.colour)(t));
    }
    c.line(x, y, x, y + height, 1, black);
    c.line(x + 14, y, x + 14, y + height, 1, black);
    for k in 0..=4 {
        let t = 1.0 - 0.5 * k as f64;
        let yy = y + (height as f64 * k as f64 / 4.0).round() as i64;
        c.line(x + 14, yy, x + 18, yy, 1, black);
        let v = t * bar.scale;
        c.text(x + 21, yy - 4, &format!("{v:.3}"), 1, black);
    }
    c.text(x - 6, y + height + 6, &bar.label, 1, black);
}
