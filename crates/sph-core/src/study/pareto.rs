//! The Pareto front of runs in (cost, error): runs that no other run beats on both.

/// Indices of the Pareto-optimal points (minimal cost and error), in ascending cost. Points with a
/// non-finite coordinate are never on the front.
pub fn front(cost: &[f64], error: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..cost.len()).filter(|&i| cost[i].is_finite() && error[i].is_finite()).collect();
    idx.sort_by(|&a, &b| cost[a].total_cmp(&cost[b]).then(error[a].total_cmp(&error[b])));
    let mut best = f64::INFINITY;
    idx.into_iter()
        .filter(|&i| {
            let keep = error[i] < best;
            if keep {
                best = error[i];
            }
            keep
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn keeps_only_undominated_points() {
        let cost = [1.0, 2.0, 3.0, 4.0, 2.5];
        let error = [0.5, 0.6, 0.2, 0.1, f64::NAN];
        assert_eq!(super::front(&cost, &error), vec![0, 2, 3]);
    }
}
