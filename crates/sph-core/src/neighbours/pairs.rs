//! The per-pair values the neighbour walk computes once for every term of a pass: for a block of
//! destination particles and one source set, each pair within the kernel support with its
//! separation r_ij = x_i − x_j (minimum image), distance r and kernel factor fac = (dW/dr)/r (and W
//! when a term asks for it). The walk itself is [`crate::scheme::pass::walk`].

use crate::dim::Dim;
use std::ops::Range;

/// One neighbour pair.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pair<V> {
    /// Source particle (storage index).
    pub j: u32,
    /// |r_ij|.
    pub r: f64,
    /// (dW/dr)/r, so that ∇_i W_ij = fac · r_ij.
    pub fac: f64,
    /// W(r), when a term of the pass asks for it (else 0).
    pub w: f64,
    /// r_ij = x_i − x_j (minimum image on periodic axes).
    pub r_ij: V,
}

/// Pairs of a block of destinations with one source set.
#[derive(Clone, Debug)]
pub struct Pairs<D: Dim> {
    /// Pairs of the k-th destination of the block are `first[k]..first[k + 1]`.
    pub first: Vec<u32>,
    /// The pairs, destination by destination.
    pub list: Vec<Pair<D::Vector>>,
}

impl<D: Dim> Default for Pairs<D> {
    fn default() -> Self {
        Self { first: Vec::new(), list: Vec::new() }
    }
}

impl<D: Dim> Pairs<D> {
    /// The pairs of the k-th destination of the block.
    #[inline(always)]
    pub fn of(&self, k: usize) -> &[Pair<D::Vector>] {
        &self.list[self.range(k)]
    }

    /// Their index range in `list`.
    #[inline(always)]
    pub fn range(&self, k: usize) -> Range<usize> {
        self.first[k] as usize..self.first[k + 1] as usize
    }

    /// Empty the buffer for a new block.
    pub fn clear(&mut self) {
        self.first.clear();
        self.list.clear();
        self.first.push(0);
    }
}
