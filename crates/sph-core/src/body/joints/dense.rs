//! Small dense symmetric positive-definite solve (Cholesky) with detection of dependent rows.

/// A Cholesky pivot below this fraction of its diagonal entry marks a dependent row.
const PIVOT_TOL: f64 = 1e-10;

/// Dense symmetric positive-definite solve by Cholesky. On a (near-)zero pivot, returns the rows
/// involved: the failing row and the earlier rows it is a combination of.
pub(super) fn cholesky_solve(g: &[Vec<f64>], rhs: &[f64]) -> Result<Vec<f64>, Vec<usize>> {
    let n = rhs.len();
    let mut l = vec![vec![0.0; n]; n];
    for k in 0..n {
        let d = g[k][k] - (0..k).map(|j| l[k][j] * l[k][j]).sum::<f64>();
        if d.is_nan() || d <= PIVOT_TOL * g[k][k] || g[k][k] <= 0.0 {
            // Row k depends on rows 0..k: solve G₀₀ c = G₀ₖ with the factor so far.
            let mut rows = vec![k];
            if g[k][k] > 0.0 && k > 0 {
                let c = back(&l, &forward(&l, &(0..k).map(|i| g[i][k]).collect::<Vec<_>>()));
                let cmax = c.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                rows.extend((0..k).filter(|&i| c[i].abs() > 1e-6 * cmax));
            }
            rows.sort_unstable();
            return Err(rows);
        }
        l[k][k] = d.sqrt();
        for i in k + 1..n {
            l[i][k] = (g[i][k] - (0..k).map(|j| l[i][j] * l[k][j]).sum::<f64>()) / l[k][k];
        }
    }
    Ok(back(&l, &forward(&l, rhs)))
}

/// Solve L y = r (first r.len() rows of L).
fn forward(l: &[Vec<f64>], r: &[f64]) -> Vec<f64> {
    let n = r.len();
    let mut y = vec![0.0; n];
    for i in 0..n {
        y[i] = (r[i] - (0..i).map(|j| l[i][j] * y[j]).sum::<f64>()) / l[i][i];
    }
    y
}

/// Solve Lᵀ x = y.
fn back(l: &[Vec<f64>], y: &[f64]) -> Vec<f64> {
    let n = y.len();
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        x[i] = (y[i] - (i + 1..n).map(|j| l[j][i] * x[j]).sum::<f64>()) / l[i][i];
    }
    x
}
