//! Convergence with resolution: the observed order from three systematically refined runs and
//! Richardson extrapolation (Roache 1998, "Verification and Validation in Computational Science and
//! Engineering", §5.4; Richardson 1911), and the least-squares order of an error against dx.

/// Least-squares slope of y against x.
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// Order p of `error ∝ dx^p`: the least-squares slope of ln error against ln dx. `None` with fewer
/// than two distinct dx or a non-positive error.
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(e > 0.0)` also rejects NaN
pub fn fitted_order(dx: &[f64], error: &[f64]) -> Option<f64> {
    if dx.len() < 2 || error.iter().any(|&e| !(e > 0.0) || !e.is_finite()) {
        return None;
    }
    let lx: Vec<f64> = dx.iter().map(|d| d.ln()).collect();
    if lx.iter().all(|&l| (l - lx[0]).abs() < 1e-12) {
        return None;
    }
    let ly: Vec<f64> = error.iter().map(|e| e.ln()).collect();
    Some(slope(&lx, &ly))
}

/// Euclidean norm of a - b.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

/// Observed order and Richardson extrapolation from three solutions q1, q2, q3 (coarse to fine) at
/// spacings dx1 > dx2 > dx3 with refinement ratio r = dx1/dx2 ≈ dx2/dx3:
/// p = ln(‖q1 - q2‖ / ‖q2 - q3‖) / ln r (Roache eq. 5.4.1) and q_ext = q3 + (q3 - q2)/(r^p - 1).
#[derive(Clone, Debug)]
pub struct Richardson {
    /// Observed order p.
    pub order: f64,
    /// Refinement ratio r (geometric mean of the two ratios).
    pub ratio: f64,
    /// Extrapolated solution q_ext.
    pub extrapolated: Vec<f64>,
}

impl Richardson {
    /// Estimate from three levels; `None` when the differences do not shrink (no asymptotic range).
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // the negations also reject NaN
    pub fn estimate(dx: [f64; 3], q: [&[f64]; 3]) -> Option<Self> {
        let ratio = (dx[0] / dx[2]).sqrt();
        let (d12, d23) = (distance(q[0], q[1]), distance(q[1], q[2]));
        if !(ratio > 1.0) || !(d23 > 0.0) || !(d12 > d23) {
            return None;
        }
        let order = (d12 / d23).ln() / ratio.ln();
        let f = 1.0 / (ratio.powf(order) - 1.0);
        let extrapolated = q[2].iter().zip(q[1]).map(|(a, b)| a + (a - b) * f).collect();
        Some(Self { order, ratio, extrapolated })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_known_order() {
        // q(dx) = 1 + 3 dx² at three levels: p = 2 and the extrapolation gives back 1.
        let q = |dx: f64| vec![1.0 + 3.0 * dx * dx, 2.0 - dx * dx];
        let (a, b, c) = (q(0.4), q(0.2), q(0.1));
        let r = Richardson::estimate([0.4, 0.2, 0.1], [&a, &b, &c]).unwrap();
        assert!((r.order - 2.0).abs() < 1e-9, "{}", r.order);
        assert!((r.extrapolated[0] - 1.0).abs() < 1e-9 && (r.extrapolated[1] - 2.0).abs() < 1e-9);
        let e: Vec<f64> = [0.4f64, 0.2, 0.1].iter().map(|d| 5.0 * d.powf(1.5)).collect();
        assert!((fitted_order(&[0.4, 0.2, 0.1], &e).unwrap() - 1.5).abs() < 1e-9);
        assert!(Richardson::estimate([0.4, 0.2, 0.1], [&c, &b, &a]).is_none(), "diverging: no estimate");
    }
}
