//! `study.png`: error against cost on log-log axes, every run a dot, the Pareto front joined by a
//! red line. Drawn with the bitmap font and PNG writer of [`crate::render`].

use super::run::Study;
use crate::error::Error;
use crate::render::Image;
use std::path::Path;

const RED: [u8; 3] = [200, 30, 30];
const BLUE: [u8; 3] = [40, 80, 200];
const GREY: [u8; 3] = [200, 200, 200];
const BLACK: [u8; 3] = [0, 0, 0];

fn line(img: &mut Image, (x0, y0): (f64, f64), (x1, y1): (f64, f64), c: [u8; 3]) {
    if ![x0, y0, x1, y1].iter().all(|v| v.is_finite() && v.abs() < 1e5) {
        return;
    }
    let n = ((x1 - x0).abs().max((y1 - y0).abs()).ceil() as usize).max(1);
    for k in 0..=n {
        let t = k as f64 / n as f64;
        let (x, y) = (x0 + t * (x1 - x0), y0 + t * (y1 - y0));
        img.put(x.round() as i64, y.round() as i64, c);
        img.put(x.round() as i64 + 1, y.round() as i64, c);
    }
}

/// Decade range [10^a, 10^b] covering the values (at least one decade).
fn decades(v: &[f64]) -> (i32, i32) {
    let lo = v.iter().fold(f64::MAX, |m, &x| m.min(x)).log10().floor() as i32;
    let hi = v.iter().fold(f64::MIN, |m, &x| m.max(x)).log10().ceil() as i32;
    (lo, hi.max(lo + 1))
}

/// Write the plot of `study` to `path`.
pub fn write(study: &Study, path: &Path) -> Result<(), Error> {
    let (w, h, left, right, top, bottom) = (800usize, 560usize, 90.0, 30.0, 40.0, 60.0);
    let mut img = Image::new(w, h);
    let pts: Vec<(f64, f64)> = study.rows.iter().map(|r| (r.cost(), r.score())).collect();
    let ok: Vec<usize> = (0..pts.len()).filter(|&i| pts[i].0 > 0.0 && pts[i].1 > 0.0 && pts[i].0.is_finite() && pts[i].1.is_finite()).collect();
    img.text(left as i64, 12, &format!("error against cost: {}", study.metric.name()), 2);
    if ok.is_empty() {
        img.text(left as i64, 200, "no run with a positive finite error", 2);
        return img.save(path);
    }
    let xs: Vec<f64> = ok.iter().map(|&i| pts[i].0).collect();
    let ys: Vec<f64> = ok.iter().map(|&i| pts[i].1).collect();
    let (xa, xb) = decades(&xs);
    let (ya, yb) = decades(&ys);
    let (pw, ph) = (w as f64 - left - right, h as f64 - top - bottom);
    let to_px = |x: f64, y: f64| {
        (left + pw * (x.log10() - xa as f64) / (xb - xa) as f64, top + ph * (1.0 - (y.log10() - ya as f64) / (yb - ya) as f64))
    };
    for d in xa..=xb {
        let (x, _) = to_px(10f64.powi(d), 1.0);
        line(&mut img, (x, top), (x, top + ph), GREY);
        img.text(x as i64 - 12, (top + ph + 8.0) as i64, &format!("1e{d}"), 2);
    }
    for d in ya..=yb {
        let (_, y) = to_px(1.0, 10f64.powi(d));
        line(&mut img, (left, y), (left + pw, y), GREY);
        img.text(8, y as i64 - 5, &format!("1e{d}"), 2);
    }
    line(&mut img, (left, top + ph), (left + pw, top + ph), BLACK);
    line(&mut img, (left, top), (left, top + ph), BLACK);
    img.text((left + pw / 2.0) as i64 - 40, h as i64 - 22, "cpu seconds", 2);
    img.text(left as i64 + 6, (top - 16.0) as i64, "error", 2);
    let front = study.pareto();
    for w in front.windows(2) {
        line(&mut img, to_px(pts[w[0]].0, pts[w[0]].1), to_px(pts[w[1]].0, pts[w[1]].1), RED);
    }
    for &i in &ok {
        let (x, y) = to_px(pts[i].0, pts[i].1);
        img.disc(x, y, 5.0, if front.contains(&i) { RED } else { BLUE });
        img.text(x as i64 + 8, y as i64 - 4, &format!("{}", i + 1), 2);
    }
    img.save(path)
}
