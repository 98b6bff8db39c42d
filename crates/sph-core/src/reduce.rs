//! Reductions over particles (time step, guard, diagnostics, body sums) through one small
//! interface. Locally they run on rayon; sums are taken over fixed blocks of particles in a fixed
//! order, so their floating-point result does not depend on the number of threads. A distributed
//! run supplies a [`Communicator`] that combines the local results across processes (the seam for
//! domain decomposition); the default is a single process.

use rayon::prelude::*;
use std::fmt::Debug;
use std::ops::Range;
use std::sync::Arc;

/// Particles per block of an ordered sum.
const SUM_BLOCK: usize = 4096;

/// Combines per-process partial results of a distributed run (all-reduce).
pub trait Communicator: Send + Sync + Debug {
    /// Global maximum of a local maximum.
    fn max(&self, local: f64) -> f64;
    /// Global sums of local sums, component-wise, in a fixed process order.
    fn sum(&self, local: &mut [f64]);
}

/// One process: local results are global.
#[derive(Clone, Copy, Debug, Default)]
pub struct SingleProcess;

impl Communicator for SingleProcess {
    fn max(&self, local: f64) -> f64 {
        local
    }
    fn sum(&self, _local: &mut [f64]) {}
}

/// The reduction interface a scheme and the diagnostics use.
#[derive(Clone, Debug)]
pub struct Reduce {
    comm: Arc<dyn Communicator>,
}

impl Default for Reduce {
    fn default() -> Self {
        Self { comm: Arc::new(SingleProcess) }
    }
}

impl Reduce {
    /// Reductions combined across processes by `comm`.
    pub fn with(comm: Arc<dyn Communicator>) -> Self {
        Self { comm }
    }

    /// max over `range` of `f(i)` (0 for an empty range).
    pub fn max(&self, range: Range<usize>, f: impl Fn(usize) -> f64 + Sync + Send) -> f64 {
        let local = range.into_par_iter().with_min_len(4096).map(f).reduce(|| 0.0, f64::max);
        self.comm.max(local)
    }

    /// Component-wise maxima of `f(i)` over `range`.
    pub fn max_n<const N: usize>(&self, range: Range<usize>, f: impl Fn(usize) -> [f64; N] + Sync + Send) -> [f64; N] {
        let local = range.into_par_iter().with_min_len(4096).map(f).reduce(
            || [0.0; N],
            |a, b| {
                let mut c = a;
                for k in 0..N {
                    c[k] = a[k].max(b[k]);
                }
                c
            },
        );
        local.map(|x| self.comm.max(x))
    }

    /// Component-wise sums of `f(i)` over `range`: each block of 4096 particles summed in index
    /// order, then the block sums in block order (the same result on any number of threads).
    pub fn sum<const N: usize>(&self, range: Range<usize>, f: impl Fn(usize) -> [f64; N] + Sync + Send) -> [f64; N] {
        let (start, end) = (range.start, range.end);
        let blocks = end.saturating_sub(start).div_ceil(SUM_BLOCK);
        let partial: Vec<[f64; N]> = (0..blocks)
            .into_par_iter()
            .map(|b| {
                let mut s = [0.0; N];
                for i in (start + b * SUM_BLOCK)..(start + (b + 1) * SUM_BLOCK).min(end) {
                    let v = f(i);
                    for k in 0..N {
                        s[k] += v[k];
                    }
                }
                s
            })
            .collect();
        let mut total = [0.0; N];
        for s in partial {
            for k in 0..N {
                total[k] += s[k];
            }
        }
        self.comm.sum(&mut total);
        total
    }

    /// The lowest index in `range` for which `pred` holds (a deterministic choice).
    pub fn first(&self, range: Range<usize>, pred: impl Fn(usize) -> bool + Sync + Send) -> Option<usize> {
        range.into_par_iter().with_min_len(4096).find_first(|&i| pred(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_do_not_depend_on_the_thread_count() {
        let f = |i: usize| [((i as f64) * 0.37).sin() * 1e3, 1.0 / (1.0 + i as f64)];
        let r = Reduce::default();
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| r.sum(0..100_003, f));
        let three = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap().install(|| r.sum(0..100_003, f));
        assert_eq!(one, three);
        assert_eq!(r.max(0..10, |i| i as f64), 9.0);
        assert_eq!(r.first(0..100, |i| i % 7 == 3), Some(3));
    }
}
