//! A pass: one neighbour walk per (destination set, source set) binding. The binding's core term
//! is fused into the walk; its optional terms are inlined into it too when they all have an inline
//! form ([`crate::terms::inline`]), else they loop over the pairs the walk stored. Parallel
//! over blocks of destinations; each destination's sum runs in a fixed neighbour order, so results
//! do not depend on the number of threads.

use crate::dim::Dim;
use crate::kernel::Kernel;
use crate::neighbours::{Pair, Pairs, Periodic, SetGrid, Walk};
use crate::particles::ParticleSet;
use crate::terms::{ForceCore, ForceInline, FusedTerm, Inline, Nothing, PairTerm, RateCore, RateInline, State};
use rayon::prelude::*;
use std::fmt::Debug;
use std::ops::{AddAssign, Range};

/// Destinations per block: the block's stored pairs stay in cache (≈ 32 × 21 pairs × 48 B in 2D at
/// h = 1.3 dx), and the optional terms' dynamic dispatch is paid once per block.
pub const BLOCK: usize = 32;

/// The source set of a walk.
pub struct Source<'a> {
    /// First storage index of the set.
    pub base: usize,
    /// Its cell grid.
    pub grid: &'a SetGrid,
}

/// The neighbour walk: for destinations `dst` (storage indices), every source particle within the
/// kernel support (pairs closer than 10⁻⁶ h, a particle with itself, are left out) adds its core
/// term `core` and the inlined optional terms `extra` to `out[k]`; with `BUF` the pairs are also
/// stored in `pairs` (with W when `with_w`) for the other optional terms.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub fn walk<D: Dim, K: Kernel, C: FusedTerm<D, O>, X: Inline<D, O>, O: AddAssign + Default + Copy, const PERIODIC: bool, const BUF: bool>(
    k: &K,
    w: &Walk<'_, D>,
    s: &State<'_, D>,
    dst: Range<usize>,
    src: &Source<'_>,
    core: &C,
    extra: &X,
    with_w: bool,
    pairs: &mut Pairs<D>,
    out: &mut [O],
) {
    if BUF {
        pairs.clear();
    }
    let s2 = k.support() * k.support();
    let eps2 = 1e-12 * w.h * w.h;
    let (x, per, lat) = (s.x, w.periodic, w.lattice);
    for (kk, i) in dst.enumerate() {
        let xi = x[i];
        let mut acc = O::default();
        let mut more = X::Acc::default();
        src.grid.for_each_range(lat, lat.cell_of::<D>(xi), |range| {
            let p = Candidate { k, s, per, core, extra, i, xi, s2, eps2, with_w };
            match &src.grid.order {
                None => {
                    let a = src.base + range.start;
                    for (o, &xj) in x[a..src.base + range.end].iter().enumerate() {
                        p.visit::<PERIODIC, BUF, O>(a + o, xj, &mut acc, &mut more, pairs);
                    }
                }
                Some(order) => {
                    for &o in &order[range] {
                        let j = src.base + o as usize;
                        p.visit::<PERIODIC, BUF, O>(j, x[j], &mut acc, &mut more, pairs);
                    }
                }
            }
        });
        out[kk] += acc;
        extra.finish(more, &mut out[kk]);
        if BUF {
            pairs.first.push(pairs.list.len() as u32);
        }
    }
}

/// What the walk knows about destination i while it tests candidates j.
struct Candidate<'a, D: Dim, K, C, X> {
    k: &'a K,
    s: &'a State<'a, D>,
    per: &'a Periodic<D>,
    core: &'a C,
    extra: &'a X,
    i: usize,
    xi: D::Vector,
    s2: f64,
    eps2: f64,
    with_w: bool,
}

impl<D: Dim, K: Kernel, C, X> Candidate<'_, D, K, C, X> {
    /// Add candidate j at `xj` if it lies within the support.
    #[inline(always)]
    fn visit<const PERIODIC: bool, const BUF: bool, O>(&self, j: usize, xj: D::Vector, acc: &mut O, more: &mut X::Acc, pairs: &mut Pairs<D>)
    where
        C: FusedTerm<D, O>,
        X: Inline<D, O>,
    {
        let r_ij = if PERIODIC { self.per.wrap(self.xi - xj) } else { self.xi - xj };
        let r2 = D::norm2(r_ij);
        if r2 >= self.s2 || r2 < self.eps2 {
            return;
        }
        let r = r2.sqrt();
        let fac = self.k.fac(r);
        self.core.pair(self.s, self.i, j, r_ij, r, fac, acc);
        self.extra.pair(self.s, self.i, j, r_ij, r, fac, more);
        if BUF {
            pairs.list.push(Pair { j: j as u32, r, fac, w: if self.with_w { self.k.w(r) } else { 0.0 }, r_ij });
        }
    }
}

/// A binding's core term, dispatched once per block to the walk compiled for it.
pub trait CoreTerm<D: Dim, O>: Copy + Send + Sync + Debug {
    /// The optional terms the walk can inline beside this core term.
    type Extra: Inline<D, O>;
    /// What `sph check` prints.
    fn describe(&self) -> String;
    /// Run the walk with this core term and the inlined terms `extra`.
    #[allow(clippy::too_many_arguments)]
    fn walk<K: Kernel, X: Inline<D, O>, const PERIODIC: bool, const BUF: bool>(&self, k: &K, w: &Walk<'_, D>, s: &State<'_, D>, dst: Range<usize>, src: &Source<'_>, extra: &X, with_w: bool, pairs: &mut Pairs<D>, out: &mut [O]);
}

impl<D: Dim> CoreTerm<D, D::Vector> for ForceCore {
    type Extra = ForceInline;
    fn describe(&self) -> String {
        match self {
            ForceCore::Pressure(t) => FusedTerm::<D, D::Vector>::describe(t),
            ForceCore::WallPressure(t) => FusedTerm::<D, D::Vector>::describe(t),
            ForceCore::MultiFluidPressure(t) => FusedTerm::<D, D::Vector>::describe(t),
            ForceCore::MultiFluidWallPressure(t) => FusedTerm::<D, D::Vector>::describe(t),
            ForceCore::BoundaryForce(t) => FusedTerm::<D, D::Vector>::describe(t),
        }
    }
    fn walk<K: Kernel, X: Inline<D, D::Vector>, const PERIODIC: bool, const BUF: bool>(&self, k: &K, w: &Walk<'_, D>, s: &State<'_, D>, dst: Range<usize>, src: &Source<'_>, extra: &X, with_w: bool, pairs: &mut Pairs<D>, out: &mut [D::Vector]) {
        match self {
            ForceCore::Pressure(t) => walk::<D, K, _, X, _, PERIODIC, BUF>(k, w, s, dst, src, t, extra, with_w, pairs, out),
            ForceCore::WallPressure(t) => walk::<D, K, _, X, _, PERIODIC, BUF>(k, w, s, dst, src, t, extra, with_w, pairs, out),
            ForceCore::MultiFluidPressure(t) => walk::<D, K, _, X, _, PERIODIC, BUF>(k, w, s, dst, src, t, extra, with_w, pairs, out),
            ForceCore::MultiFluidWallPressure(t) => walk::<D, K, _, X, _, PERIODIC, BUF>(k, w, s, dst, src, t, extra, with_w, pairs, out),
            ForceCore::BoundaryForce(t) => walk::<D, K, _, X, _, PERIODIC, BUF>(k, w, s, dst, src, t, extra, with_w, pairs, out),
        }
    }
}

impl<D: Dim> CoreTerm<D, f64> for RateCore {
    type Extra = RateInline<D>;
    fn describe(&self) -> String {
        match self {
            RateCore::Continuity(t) => FusedTerm::<D, f64>::describe(t),
            RateCore::VolumeContinuity(t) => FusedTerm::<D, f64>::describe(t),
        }
    }
    fn walk<K: Kernel, X: Inline<D, f64>, const PERIODIC: bool, const BUF: bool>(&self, k: &K, w: &Walk<'_, D>, s: &State<'_, D>, dst: Range<usize>, src: &Source<'_>, extra: &X, with_w: bool, pairs: &mut Pairs<D>, out: &mut [f64]) {
        match self {
            RateCore::Continuity(t) => walk::<D, K, _, X, _, PERIODIC, BUF>(k, w, s, dst, src, t, extra, with_w, pairs, out),
            RateCore::VolumeContinuity(t) => walk::<D, K, _, X, _, PERIODIC, BUF>(k, w, s, dst, src, t, extra, with_w, pairs, out),
        }
    }
}

/// The terms acting on one destination set from one source set.
#[derive(Clone, Debug)]
pub struct Binding<D: Dim, O, C: CoreTerm<D, O>> {
    /// Source set index.
    pub src: usize,
    /// The core term fused into the walk, if any.
    pub core: Option<C>,
    /// Optional terms, in order.
    pub terms: Vec<Box<dyn PairTerm<D, O>>>,
    /// The optional terms' inline form, when the binding has a core term and every optional term
    /// has one: the walk then evaluates them and stores no pairs.
    pub inline: Option<C::Extra>,
}

/// Every binding of one destination set.
#[derive(Clone, Debug)]
pub struct Target<D: Dim, O, C: CoreTerm<D, O>> {
    /// Destination set index.
    pub dst: usize,
    /// Its bindings (source sets in set order).
    pub bindings: Vec<Binding<D, O, C>>,
}

/// The bindings of one pass, by destination set.
#[derive(Clone, Debug)]
pub struct Pass<D: Dim, O, C: CoreTerm<D, O>> {
    /// Destination sets with at least one term.
    pub targets: Vec<Target<D, O, C>>,
}

impl<D: Dim, O, C: CoreTerm<D, O>> Pass<D, O, C> {
    /// Build from a function giving the terms of each (dst, src) pair of sets.
    pub fn build(sets: &[ParticleSet], mut terms: impl FnMut(usize, usize) -> (Option<C>, Vec<Box<dyn PairTerm<D, O>>>)) -> Self {
        let mut targets = Vec::new();
        for dst in 0..sets.len() {
            let bindings: Vec<Binding<D, O, C>> = (0..sets.len())
                .filter_map(|src| {
                    let (core, t) = terms(dst, src);
                    let inline = if core.is_some() && !t.is_empty() { C::Extra::collect(&t) } else { None };
                    ((core.is_some() || !t.is_empty()) && !sets[src].is_empty()).then_some(Binding { src, core, terms: t, inline })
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
                let terms: Vec<String> = b.core.iter().map(|c| c.describe()).chain(b.terms.iter().map(|x| x.describe())).collect();
                out.push(format!("{} ← {}: {}", sets[t.dst].name, sets[b.src].name, terms.join("; ")));
            }
        }
        out
    }
}

/// Evaluate `pass` into `out` (storage-wide, one entry per particle): every destination of a
/// target set gets the sum of its terms (overwriting), other entries are left as they are.
pub fn run<D: Dim, K: Kernel, O: AddAssign + Copy + Default + Send + Sync, C: CoreTerm<D, O>, const PERIODIC: bool>(
    k: &K,
    walk: &Walk<'_, D>,
    state: &State<'_, D>,
    pass: &Pass<D, O, C>,
    out: &mut [O],
) {
    for t in &pass.targets {
        run_target::<D, K, O, C, PERIODIC>(k, walk, state, t, out);
    }
}

/// [`run`] for one target set.
pub fn run_target<D: Dim, K: Kernel, O: AddAssign + Copy + Default + Send + Sync, C: CoreTerm<D, O>, const PERIODIC: bool>(
    k: &K,
    walk: &Walk<'_, D>,
    state: &State<'_, D>,
    t: &Target<D, O, C>,
    out: &mut [O],
) {
    let range = walk.sets[t.dst].range.clone();
    out[range.clone()].par_chunks_mut(BLOCK).enumerate().for_each_init(Pairs::<D>::default, |pairs, (c, block)| {
        block.fill(O::default());
        let i0 = range.start + c * BLOCK;
        let dst = i0..i0 + block.len();
        for b in &t.bindings {
            let src = Source { base: walk.sets[b.src].range.start, grid: &walk.grids[b.src] };
            let with_w = b.terms.iter().any(|x| x.needs_w());
            match (&b.core, b.terms.is_empty(), &b.inline) {
                (Some(core), true, _) => core.walk::<K, Nothing, PERIODIC, false>(k, walk, state, dst.clone(), &src, &Nothing, false, pairs, block),
                (Some(core), false, Some(x)) => {
                    core.walk::<K, C::Extra, PERIODIC, false>(k, walk, state, dst.clone(), &src, x, false, pairs, block);
                    continue;
                }
                (Some(core), false, None) => core.walk::<K, Nothing, PERIODIC, true>(k, walk, state, dst.clone(), &src, &Nothing, with_w, pairs, block),
                (None, _, _) => crate::scheme::pass::walk::<D, K, Nothing, Nothing, O, PERIODIC, true>(k, walk, state, dst.clone(), &src, &Nothing, &Nothing, with_w, pairs, block),
            }
            for term in &b.terms {
                term.add(state, dst.clone(), pairs, block);
            }
        }
    });
}

/// [`run_target`] for a target whose bindings have no core term, from pairs a stored neighbour
/// list supplies instead of a walk of the grids: `fill(dst, src, with_w, pairs)` writes into
/// `pairs` the pairs of destinations `dst` with source set `src` as [`walk`] would store them (the
/// same pairs, values and order), so the sums are those of [`run_target`] to the bit.
pub fn run_listed<D: Dim, O: AddAssign + Copy + Default + Send + Sync, C: CoreTerm<D, O>>(
    walk: &Walk<'_, D>,
    state: &State<'_, D>,
    t: &Target<D, O, C>,
    fill: &(impl Fn(Range<usize>, usize, bool, &mut Pairs<D>) + Sync),
    out: &mut [O],
) {
    debug_assert!(t.bindings.iter().all(|b| b.core.is_none()));
    let range = walk.sets[t.dst].range.clone();
    out[range.clone()].par_chunks_mut(BLOCK).enumerate().for_each_init(Pairs::<D>::default, |pairs, (c, block)| {
        block.fill(O::default());
        let i0 = range.start + c * BLOCK;
        let dst = i0..i0 + block.len();
        for b in &t.bindings {
            fill(dst.clone(), b.src, b.terms.iter().any(|x| x.needs_w()), pairs);
            for term in &b.terms {
                term.add(state, dst.clone(), pairs, block);
            }
        }
    });
}
