//! A pass: one neighbour walk per (destination set, source set) binding, with every term bound to
//! that pair of sets adding to one output per destination (an acceleration or a density rate).
//! Parallel over blocks of destinations; each destination's sum runs in a fixed neighbour order,
//! so results do not depend on the number of threads.

use crate::dim::Dim;
use crate::kernel::Kernel;
use crate::neighbours::pairs::{collect, Source};
use crate::neighbours::{Pairs, Walk};
use crate::particles::ParticleSet;
use crate::terms::{PairTerm, State};
use rayon::prelude::*;

/// Destinations per block: the block's pairs stay in the first-level cache (≈ 32 × 21 pairs × 44 B
/// in 2D at h = 1.3 dx), and the terms' dynamic dispatch is paid once per block.
pub const BLOCK: usize = 32;

/// The terms acting on one destination set from one source set.
#[derive(Clone, Debug)]
pub struct Binding<D: Dim, O> {
    /// Source set index.
    pub src: usize,
    /// Terms, in order.
    pub terms: Vec<Box<dyn PairTerm<D, O>>>,
}

/// Every binding of one destination set.
#[derive(Clone, Debug)]
pub struct Target<D: Dim, O> {
    /// Destination set index.
    pub dst: usize,
    /// Its bindings (source sets in set order).
    pub bindings: Vec<Binding<D, O>>,
}

/// The bindings of one pass, by destination set.
#[derive(Clone, Debug)]
pub struct Pass<D: Dim, O> {
    /// Destination sets with at least one term.
    pub targets: Vec<Target<D, O>>,
}

impl<D: Dim, O> Default for Pass<D, O> {
    fn default() -> Self {
        Self { targets: Vec::new() }
    }
}

impl<D: Dim, O> Pass<D, O> {
    /// Build from a function giving the terms of each (dst, src) pair of sets.
    pub fn build(sets: &[ParticleSet], mut terms: impl FnMut(usize, usize) -> Vec<Box<dyn PairTerm<D, O>>>) -> Self {
        let mut targets = Vec::new();
        for dst in 0..sets.len() {
            let bindings: Vec<Binding<D, O>> = (0..sets.len())
                .filter_map(|src| {
                    let t = terms(dst, src);
                    (!t.is_empty() && !sets[src].is_empty()).then_some(Binding { src, terms: t })
                })
                .collect();
            if !bindings.is_empty() && !sets[dst].is_empty() {
                targets.push(Target { dst, bindings });
            }
        }
        Pass { targets }
    }

    /// True when a destination set has terms in this pass.
    pub fn writes(&self, dst: usize) -> bool {
        self.targets.iter().any(|t| t.dst == dst)
    }

    /// One line per binding: `dst ← src: term; term`.
    pub fn describe(&self, sets: &[ParticleSet]) -> Vec<String> {
        let mut out = Vec::new();
        for t in &self.targets {
            for b in &t.bindings {
                let terms: Vec<String> = b.terms.iter().map(|x| x.describe()).collect();
                out.push(format!("{} ← {}: {}", sets[t.dst].name, sets[b.src].name, terms.join("; ")));
            }
        }
        out
    }
}

/// Evaluate `pass` into `out` (storage-wide, one entry per particle): every destination of a
/// target set gets the sum of its terms (overwriting), other entries are left as they are.
pub fn run<D: Dim, K: Kernel, O: Copy + Default + Send + Sync, const PERIODIC: bool>(
    k: &K,
    walk: &Walk<'_, D>,
    state: &State<'_, D>,
    pass: &Pass<D, O>,
    out: &mut [O],
) {
    for t in &pass.targets {
        let range = walk.sets[t.dst].range.clone();
        let with_w: Vec<bool> = t.bindings.iter().map(|b| b.terms.iter().any(|x| x.needs_w())).collect();
        out[range.clone()].par_chunks_mut(BLOCK).enumerate().for_each_init(Pairs::<D>::default, |pairs, (c, block)| {
            block.fill(O::default());
            let i0 = range.start + c * BLOCK;
            let dst = i0..i0 + block.len();
            for (b, &w) in t.bindings.iter().zip(&with_w) {
                let src = Source { base: walk.sets[b.src].range.start, grid: &walk.grids[b.src] };
                collect::<D, K, PERIODIC>(k, walk.h, walk.lattice, walk.periodic, state.x, dst.clone(), &src, w, pairs);
                for term in &b.terms {
                    term.add(state, dst.clone(), pairs, block);
                }
            }
        });
    }
}
