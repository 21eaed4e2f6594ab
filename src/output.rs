//! Pictures and tables for people: particle maps and x–y curves as PNG, CSV tables, all written
//! atomically (to a temporary file in the same folder, then renamed), so an interrupted run never
//! leaves a half-written file that looks complete.

use crate::failure::FailureMode;
use crate::math::Vector;
use font8x8::UnicodeFonts;
use std::io::Write;
use std::path::Path;

/// An RGB colour.
pub type Rgb = [u8; 3];

/// Write `bytes` to `path` atomically (temporary file + rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

/// Write a CSV table (header + rows) atomically.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> std::io::Result<()> {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        let line: Vec<String> = r.iter().map(|v| format!("{v:.6e}")).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    write_atomic(path, s.as_bytes())
}

/// A raster image with simple drawing primitives and an 8×8 bitmap font.
#[derive(Clone, Debug)]
pub struct Canvas {
    width: usize,
    height: usize,
    pixels: Vec<Rgb>,
}

impl Canvas {
    /// A white canvas.
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            pixels: vec![[255, 255, 255]; width * height],
        }
    }
    /// Width in pixels.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height in pixels.
    pub fn height(&self) -> usize {
        self.height
    }
    /// Colour of pixel (x, y), y downwards.
    pub fn pixel(&self, x: usize, y: usize) -> Rgb {
        self.pixels[y * self.width + x]
    }
    /// Set one pixel (ignored outside the canvas).
    pub fn set(&mut self, x: i64, y: i64, c: Rgb) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            self.pixels[y as usize * self.width + x as usize] = c;
        }
    }
    /// Filled axis-aligned rectangle from (x0, y0) to (x1, y1) inclusive.
    pub fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgb) {
        for y in y0.min(y1)..=y0.max(y1) {
            for x in x0.min(x1)..=x0.max(x1) {
                self.set(x, y, c);
            }
        }
    }
    /// Line of width 1–3 px (Bresenham).
    pub fn line(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, width: i64, c: Rgb) {
        let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
        let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
        let (mut x, mut y, mut err) = (x0, y0, dx + dy);
        let r = (width - 1) / 2;
        loop {
            self.fill_rect(
                x - r,
                y - r,
                x + r + (width - 1) % 2,
                y + r + (width - 1) % 2,
                c,
            );
            if x == x1 && y == y1 {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }
    /// Text with the 8×8 font scaled by `scale`, top-left at (x, y).
    pub fn text(&mut self, x: i64, y: i64, s: &str, scale: i64, c: Rgb) {
        for (k, ch) in s.chars().enumerate() {
            let glyph = font8x8::BASIC_FONTS
                .get(ch)
                .or_else(|| font8x8::LATIN_FONTS.get(ch))
                .or_else(|| font8x8::GREEK_FONTS.get(ch))
                .unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits & (1 << col) != 0 {
                        let px = x + (k as i64 * 8 + col) * scale;
                        let py = y + row as i64 * scale;
                        self.fill_rect(px, py, px + scale - 1, py + scale - 1, c);
                    }
                }
            }
        }
    }
    /// Width of `s` in pixels at `scale`.
    pub fn text_width(s: &str, scale: i64) -> i64 {
        s.chars().count() as i64 * 8 * scale
    }
    /// Encode as PNG.
    pub fn to_png(&self) -> std::io::Result<Vec<u8>> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width as u32, self.height as u32);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header().map_err(std::io::Error::other)?;
            let data: Vec<u8> = self.pixels.iter().flatten().copied().collect();
            w.write_image_data(&data).map_err(std::io::Error::other)?;
        }
        Ok(out)
    }
    /// Write as PNG, atomically.
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        write_atomic(path, &self.to_png()?)
    }
}

/// Colour of a failure mode: intact light grey, tensile red, shear blue, pre-existing black.
pub fn mode_colour(m: FailureMode) -> Rgb {
    match m {
        FailureMode::Intact => [205, 205, 205],
        FailureMode::Tensile => [215, 30, 30],
        FailureMode::Shear => [30, 80, 220],
        FailureMode::PreExisting => [20, 20, 20],
    }
}

/// Blue–white–red diverging colour map for t ∈ \[−1, 1\] (negative = compression blue).
pub fn diverging(t: f64) -> Rgb {
    let t = t.clamp(-1.0, 1.0);
    let lerp = |a: f64, b: f64, s: f64| (a + (b - a) * s).round() as u8;
    if t < 0.0 {
        let s = -t;
        [
            lerp(255.0, 40.0, s),
            lerp(255.0, 70.0, s),
            lerp(255.0, 200.0, s),
        ]
    } else {
        [
            lerp(255.0, 200.0, t),
            lerp(255.0, 30.0, t),
            lerp(255.0, 30.0, t),
        ]
    }
}

/// The window and scale of a particle map.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct MapView {
    /// Lower-left corner of the window \[m\].
    pub lo: Vector,
    /// Upper-right corner of the window \[m\].
    pub hi: Vector,
    /// Image width in pixels (the height follows the window's aspect ratio).
    pub width_px: usize,
    /// Particle spacing \[m\]: each particle is drawn as a square of this size.
    pub dx: f64,
}

/// A particle map: each particle drawn as a square of its spacing, coloured by `colour(i)`, in
/// the window of `view`, with a title and an optional legend of (colour, label) pairs.
pub fn particle_map(
    positions: &[Vector],
    view: &MapView,
    title: &str,
    legend: &[(Rgb, String)],
    colour: impl Fn(usize) -> Rgb,
) -> Canvas {
    let MapView {
        lo,
        hi,
        width_px,
        dx,
    } = *view;
    let margin = 10i64;
    let header = 28i64;
    let legend_h = if legend.is_empty() {
        0
    } else {
        20 * legend.len() as i64 + 10
    };
    let plot_w = width_px as i64 - 2 * margin;
    let scale = plot_w as f64 / (hi.x - lo.x);
    let plot_h = ((hi.y - lo.y) * scale).ceil() as i64;
    let mut c = Canvas::new(width_px, (plot_h + header + legend_h + 2 * margin) as usize);
    let ts = if Canvas::text_width(title, 2) <= width_px as i64 - 2 * margin {
        2
    } else {
        1
    };
    c.text(margin, 8, title, ts, [0, 0, 0]);
    let half = ((0.5 * dx * scale).ceil() as i64).max(1);
    let to_px = |p: Vector| {
        (
            margin + ((p.x - lo.x) * scale).round() as i64,
            header + margin + ((hi.y - p.y) * scale).round() as i64,
        )
    };
    for (i, &p) in positions.iter().enumerate() {
        let (x, y) = to_px(p);
        c.fill_rect(x - half, y - half, x + half - 1, y + half - 1, colour(i));
    }
    let y0 = header + 2 * margin + plot_h;
    for (k, (col, label)) in legend.iter().enumerate() {
        let y = y0 + 20 * k as i64;
        c.fill_rect(margin, y, margin + 14, y + 14, *col);
        c.text(margin + 22, y + 3, label, 1, [0, 0, 0]);
    }
    c
}

/// One curve of an x–y plot.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub colour: Rgb,
    /// Draw markers instead of a line.
    pub markers: bool,
}

fn nice_step(range: f64) -> f64 {
    let raw = range / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    mag * if f < 1.5 {
        1.0
    } else if f < 3.5 {
        2.0
    } else if f < 7.5 {
        5.0
    } else {
        10.0
    }
}

fn fmt_tick(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if v.abs() >= 1e4 || v.abs() < 1e-2 {
        format!("{v:.1e}")
    } else {
        let digits = (-step.log10().floor()).max(0.0) as usize;
        format!("{v:.digits$}")
    }
}

/// Transform of the x or y axis.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Axis {
    /// Linear.
    Linear,
    /// Base-10 logarithmic (positive data only).
    Log,
}

/// An x–y line plot with axes, ticks, labels and a legend.
pub fn plot(
    series: &[Series],
    title: &str,
    xlabel: &str,
    ylabel: &str,
    axes: (Axis, Axis),
    size: (usize, usize),
) -> Canvas {
    let (w, h) = (size.0 as i64, size.1 as i64);
    let (left, right, top, bottom) = (90i64, 20i64, 40i64, 60i64);
    let mut c = Canvas::new(size.0, size.1);
    let tr = |v: f64, a: Axis| if a == Axis::Log { v.log10() } else { v };
    let pts = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .filter(|p| (axes.0 == Axis::Linear || p.0 > 0.0) && (axes.1 == Axis::Linear || p.1 > 0.0));
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in pts {
        let (x, y) = (tr(p.0, axes.0), tr(p.1, axes.1));
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if axes.1 == Axis::Linear {
        y0 = y0.min(0.0);
    }
    if x1 - x0 <= 0.0 {
        x1 = x0 + 1.0;
    }
    if y1 - y0 <= 0.0 {
        y1 = y0 + 1.0;
    }
    let pad = 0.05 * (y1 - y0);
    y1 += pad;
    if axes.1 == Axis::Log {
        y0 -= pad;
    }
    let px = |x: f64| left + ((x - x0) / (x1 - x0) * (w - left - right) as f64).round() as i64;
    let py =
        |y: f64| h - bottom - ((y - y0) / (y1 - y0) * (h - top - bottom) as f64).round() as i64;
    let black = [0, 0, 0];
    let grey = [225, 225, 225];
    c.text(left, 12, title, 2, black);
    // Ticks and grid.
    let ticks = |a: f64, b: f64, axis: Axis| -> Vec<(f64, String)> {
        if axis == Axis::Log {
            (a.floor() as i64..=b.ceil() as i64)
                .map(|e| e as f64)
                .filter(|e| *e >= a && *e <= b)
                .map(|e| (e, format!("1e{e}")))
                .collect()
        } else {
            let st = nice_step(b - a);
            let mut v = (a / st).ceil() * st;
            let mut out = Vec::new();
            while v <= b + 1e-9 * st {
                out.push((v, fmt_tick(v, st)));
                v += st;
            }
            out
        }
    };
    for (v, label) in ticks(x0, x1, axes.0) {
        let x = px(v);
        c.line(x, top, x, h - bottom, 1, grey);
        c.line(x, h - bottom, x, h - bottom + 5, 1, black);
        c.text(
            x - Canvas::text_width(&label, 1) / 2,
            h - bottom + 10,
            &label,
            1,
            black,
        );
    }
    for (v, label) in ticks(y0, y1, axes.1) {
        let y = py(v);
        c.line(left, y, w - right, y, 1, grey);
        c.line(left - 5, y, left, y, 1, black);
        c.text(
            left - 8 - Canvas::text_width(&label, 1),
            y - 4,
            &label,
            1,
            black,
        );
    }
    c.line(left, h - bottom, w - right, h - bottom, 1, black);
    c.line(left, top, left, h - bottom, 1, black);
    c.text(
        (w - Canvas::text_width(xlabel, 1)) / 2,
        h - 22,
        xlabel,
        1,
        black,
    );
    c.text(8, top - 14, ylabel, 1, black);
    for s in series {
        let mut last: Option<(i64, i64)> = None;
        for p in &s.points {
            if !(p.0.is_finite() && p.1.is_finite())
                || (axes.0 == Axis::Log && p.0 <= 0.0)
                || (axes.1 == Axis::Log && p.1 <= 0.0)
            {
                continue;
            }
            let q = (px(tr(p.0, axes.0)), py(tr(p.1, axes.1)));
            if s.markers {
                c.fill_rect(q.0 - 3, q.1 - 3, q.0 + 3, q.1 + 3, s.colour);
            } else if let Some(l) = last {
                c.line(l.0, l.1, q.0, q.1, 2, s.colour);
            }
            last = Some(q);
        }
    }
    for (k, s) in series.iter().enumerate() {
        let y = top + 8 + 16 * k as i64;
        let x = w - right - 10 - Canvas::text_width(&s.label, 1) - 24;
        c.fill_rect(x, y, x + 16, y + 3, s.colour);
        c.text(x + 22, y - 2, &s.label, 1, black);
    }
    c
}
