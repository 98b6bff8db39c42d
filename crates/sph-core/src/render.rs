//! PNG pictures of a frame: particles as discs coloured by a field, with a labelled colour bar.
//! Fluid is coloured; walls are drawn grey. 3D frames are shown projected on the x-(last axis) plane.

use crate::error::Error;
use crate::io::Frame;
use std::path::Path;

/// Field to colour by.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Field {
    /// |v| [m/s].
    Speed,
    /// P [Pa].
    Pressure,
    /// ρ [kg/m³].
    Density,
    /// Fluid index.
    Material,
    /// A tracer (`[[tracer]]`) by name.
    Tracer(String),
}

impl std::str::FromStr for Field {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "speed" => Ok(Field::Speed),
            "pressure" => Ok(Field::Pressure),
            "density" => Ok(Field::Density),
            "material" => Ok(Field::Material),
            // Any other name is a tracer; a frame without it is refused by `render`.
            t if !t.is_empty() && t.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') => Ok(Field::Tracer(t.to_string())),
            _ => Err(format!("unknown field `{s}` (speed, pressure, density, material, or a tracer's name)")),
        }
    }
}

impl Field {
    fn label(&self) -> String {
        match self {
            Field::Speed => "speed m/s".into(),
            Field::Pressure => "pressure pa".into(),
            Field::Density => "density kg/m3".into(),
            Field::Material => "material".into(),
            Field::Tracer(t) => t.clone(),
        }
    }

    /// The field's name (`speed`, ..., or the tracer's), e.g. for file names.
    pub fn name(&self) -> &str {
        match self {
            Field::Speed => "speed",
            Field::Pressure => "pressure",
            Field::Density => "density",
            Field::Material => "material",
            Field::Tracer(t) => t,
        }
    }
}

/// Colour map (a viridis approximation by 5 control points).
fn colormap(t: f64) -> [u8; 3] {
    const C: [[f64; 3]; 5] = [[68., 1., 84.], [59., 82., 139.], [33., 145., 140.], [94., 201., 98.], [253., 231., 37.]];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f64;
    let mut c = [0u8; 3];
    for k in 0..3 {
        c[k] = (C[i][k] * (1.0 - f) + C[i + 1][k] * f).round() as u8;
    }
    c
}

/// 3×5 glyphs: each row is 3 bits (MSB left).
fn glyph(ch: char) -> [u8; 5] {
    match ch {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 1, 1],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '.' => [0, 0, 0, 0, 2],
        '-' => [0, 0, 7, 0, 0],
        '+' => [0, 2, 7, 2, 0],
        '=' => [0, 7, 0, 7, 0],
        '/' => [1, 1, 2, 4, 4],
        ':' => [0, 2, 0, 2, 0],
        '(' => [1, 2, 2, 2, 1],
        ')' => [4, 2, 2, 2, 4],
        'a' => [2, 5, 7, 5, 5],
        'b' => [6, 5, 6, 5, 6],
        'c' => [7, 4, 4, 4, 7],
        'd' => [6, 5, 5, 5, 6],
        'e' => [7, 4, 6, 4, 7],
        'f' => [7, 4, 6, 4, 4],
        'g' => [7, 4, 5, 5, 7],
        'h' => [5, 5, 7, 5, 5],
        'i' => [7, 2, 2, 2, 7],
        'k' => [5, 5, 6, 5, 5],
        'l' => [4, 4, 4, 4, 7],
        'm' => [5, 7, 7, 5, 5],
        'n' => [6, 5, 5, 5, 5],
        'o' => [7, 5, 5, 5, 7],
        'p' => [7, 5, 7, 4, 4],
        'r' => [6, 5, 6, 5, 5],
        's' => [7, 4, 7, 1, 7],
        't' => [7, 2, 2, 2, 2],
        'u' => [5, 5, 5, 5, 7],
        'v' => [5, 5, 5, 5, 2],
        'w' => [5, 5, 7, 7, 5],
        'x' => [5, 5, 2, 5, 5],
        'y' => [5, 5, 2, 2, 2],
        _ => [0; 5],
    }
}

/// An RGB picture with a 3×5 bitmap font (also used by `study::plot`).
pub(crate) struct Image {
    pub(crate) w: usize,
    pub(crate) h: usize,
    px: Vec<u8>,
}

impl Image {
    /// A white picture.
    pub(crate) fn new(w: usize, h: usize) -> Self {
        Self { w, h, px: vec![255; 3 * w * h] }
    }
    /// Write as PNG.
    pub(crate) fn save(&self, path: &Path) -> Result<(), Error> {
        let file = std::fs::File::create(path)?;
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), self.w as u32, self.h as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(|e| Error::Output(e.to_string()))?;
        wr.write_image_data(&self.px).map_err(|e| Error::Output(e.to_string()))?;
        Ok(())
    }
    pub(crate) fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            let i = 3 * (y as usize * self.w + x as usize);
            self.px[i..i + 3].copy_from_slice(&c);
        }
    }
    pub(crate) fn disc(&mut self, cx: f64, cy: f64, r: f64, c: [u8; 3]) {
        let ri = r.ceil() as i64;
        for dy in -ri..=ri {
            for dx in -ri..=ri {
                if (dx * dx + dy * dy) as f64 <= r * r + 0.25 {
                    self.put(cx as i64 + dx, cy as i64 + dy, c);
                }
            }
        }
    }
    pub(crate) fn text(&mut self, x: i64, y: i64, s: &str, scale: i64) {
        for (n, ch) in s.to_ascii_lowercase().chars().enumerate() {
            let g = glyph(ch);
            for (row, bits) in g.iter().enumerate() {
                for col in 0..3 {
                    if bits & (4 >> col) != 0 {
                        for a in 0..scale {
                            for b in 0..scale {
                                self.put(x + (n as i64 * 4 + col) * scale + a, y + row as i64 * scale + b, [0, 0, 0]);
                            }
                        }
                    }
                }
            }
        }
    }
}

pub(crate) fn fmt_num(v: f64) -> String {
    if v == 0.0 || (v.abs() >= 0.01 && v.abs() < 1e4) {
        format!("{v:.3}")
    } else {
        format!("{v:.2e}")
    }
}

/// Render `frame` coloured by `field` to `path` (PNG, `width` pixels wide).
pub fn render(frame: &Frame, field: &Field, path: &Path, width: usize) -> Result<(), Error> {
    let tracer = match field {
        Field::Tracer(t) => Some(frame.tracer(t).ok_or_else(|| {
            let known: Vec<&str> = frame.tracers.iter().map(|t| t.0.as_str()).collect();
            Error::Output(format!("unknown field `{t}` (speed, pressure, density, material; tracers: {})", if known.is_empty() { "none".into() } else { known.join(", ") }))
        })?),
        _ => None,
    };
    let d = frame.dimension;
    let n = frame.len();
    let vert = d - 1;
    let pos = |i: usize| (frame.position[i * d], frame.position[i * d + vert]);
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for i in 0..n {
        let (x, y) = pos(i);
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if n == 0 {
        return Err(Error::Output("empty frame".into()));
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-12);
    let (bar_w, margin) = (150usize, 20usize);
    let plot_w = width.saturating_sub(bar_w + 2 * margin).max(100);
    let scale = plot_w as f64 / (x1 - x0).max(1e-3 * span);
    let plot_h = (((y1 - y0) * scale).ceil() as usize).clamp(100, 4 * plot_w);
    let h = plot_h + 2 * margin;
    let mut img = Image::new(plot_w + bar_w + 2 * margin, h);
    let value = |i: usize| -> f64 {
        match field {
            Field::Speed => (0..d).map(|k| frame.velocity[i * d + k].powi(2)).sum::<f64>().sqrt(),
            Field::Pressure => frame.pressure[i],
            Field::Density => frame.density[i],
            Field::Material => frame.material[i] as f64,
            Field::Tracer(_) => tracer.map_or(0.0, |c| c[i]),
        }
    };
    let fluid: Vec<usize> = (0..n).filter(|&i| frame.kind[i] == 0).collect();
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for &i in &fluid {
        let v = value(i);
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if fluid.is_empty() {
        lo = 0.0;
        hi = 1.0;
    }
    if hi - lo < 1e-12 * hi.abs().max(1.0) {
        hi = lo + 1.0;
    }
    // Particle radius from the mean spacing.
    let dx = if let Some(&i) = fluid.first() {
        (frame.mass[i] / frame.density[i]).powf(1.0 / d as f64)
    } else {
        span / 100.0
    };
    let r = (0.5 * dx * scale).max(1.0);
    let to_px = |x: f64, y: f64| (margin as f64 + (x - x0) * scale, margin as f64 + plot_h as f64 - (y - y0) * scale);
    for i in 0..n {
        if frame.kind[i] != 0 {
            let (px, py) = to_px(pos(i).0, pos(i).1);
            // Walls grey, rigid bodies dark red (drawn after the fluid so they stay visible).
            if !is_body(frame.kind[i]) {
                img.disc(px, py, (0.5 * r).max(1.0), [120, 120, 120]);
            }
        }
    }
    for &i in &fluid {
        let (px, py) = to_px(pos(i).0, pos(i).1);
        img.disc(px, py, r, colormap((value(i) - lo) / (hi - lo)));
    }
    for i in (0..n).filter(|&i| is_body(frame.kind[i])) {
        let (px, py) = to_px(pos(i).0, pos(i).1);
        img.disc(px, py, (0.6 * r).max(1.0), [150, 30, 30]);
    }
    // Colour bar.
    let bx = (plot_w + 2 * margin + 20) as i64;
    let (by0, by1) = (margin as i64 + 30, (h - margin) as i64 - 30);
    for y in by0..=by1 {
        let t = (by1 - y) as f64 / (by1 - by0).max(1) as f64;
        for x in bx..bx + 24 {
            img.put(x, y, colormap(t));
        }
    }
    img.text(bx, by0 - 22, &field.label(), 2);
    img.text(bx + 30, by0, &fmt_num(hi), 2);
    img.text(bx + 30, by1 - 10, &fmt_num(lo), 2);
    img.text(margin as i64, 4, &format!("t = {}", fmt_num(frame.time)), 2);

    img.save(path)
}

/// Body particles of either coupling, by their output code.
fn is_body(kind: u8) -> bool {
    kind == crate::particles::Kind::Body as u8 || kind == crate::particles::Kind::Solid as u8 || kind == crate::particles::Kind::Skin as u8
}
