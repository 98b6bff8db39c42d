//! Optional terms the neighbour walk evaluates inline, pair by pair, instead of looping over stored
//! pairs afterwards: the viscosities of a force binding and the density diffusion of a rate
//! binding, the terms nearly every scene names. The walk then stores no pairs and reads each
//! neighbour once; each term keeps its own sum, added to the output after the core term's in the
//! binding's order, so results are bit-identical to the stored-pair path.
//!
//! One compiled walk per core term serves every combination: which inlined terms are present is a
//! per-binding flag, a branch that goes the same way for every pair. A binding with any other
//! optional term (interface repulsion) keeps the stored-pair path.

use super::artificial_viscosity::ArtificialViscosity;
use super::density_diffusion::DensityDiffusion;
use super::laminar_viscosity::LaminarViscosity;
use super::{Nothing, PairTerm, State};
use crate::dim::Dim;
use crate::equations::viscosity::LaminarForm;
use std::fmt::Debug;

/// An optional term in the form the walk can inline ([`PairTerm::inline`]).
#[derive(Clone, Copy, Debug)]
pub enum Inlinable<D: Dim> {
    /// Laminar viscosity.
    LaminarViscosity(LaminarViscosity),
    /// Artificial viscosity.
    ArtificialViscosity(ArtificialViscosity),
    /// δ-SPH density diffusion.
    DensityDiffusion(DensityDiffusion<D>),
}

/// The inlined optional terms of one binding, with a per-destination sum for each.
pub trait Inline<D: Dim, O>: Copy + Send + Sync + Debug {
    /// One sum per term.
    type Acc: Copy + Default;
    /// The inline form of a binding's optional terms, when every one of them has one (in order).
    fn collect(terms: &[Box<dyn PairTerm<D, O>>]) -> Option<Self>;
    /// Add the pair (i, j) to the sums.
    #[allow(clippy::too_many_arguments)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, r: f64, fac: f64, acc: &mut Self::Acc);
    /// Add the sums to the destination's output, in the binding's order.
    fn finish(&self, acc: Self::Acc, out: &mut O);
}

impl<D: Dim, O> Inline<D, O> for Nothing {
    type Acc = ();
    fn collect(terms: &[Box<dyn PairTerm<D, O>>]) -> Option<Self> {
        terms.is_empty().then_some(Nothing)
    }
    #[inline(always)]
    fn pair(&self, _s: &State<'_, D>, _i: usize, _j: usize, _r_ij: D::Vector, _r: f64, _fac: f64, _acc: &mut ()) {}
    #[inline(always)]
    fn finish(&self, _acc: (), _out: &mut O) {}
}

/// Laminar viscosity, then artificial viscosity (the registry's order), either or both.
#[derive(Clone, Copy, Debug)]
pub struct ForceInline {
    /// Laminar viscosity, if named.
    pub laminar: Option<LaminarViscosity>,
    /// Artificial viscosity, if named.
    pub artificial: Option<ArtificialViscosity>,
    /// Both, between sets of one ν, in Monaghan's h|r| form: evaluated together with one division.
    pub shared: Option<SharedViscosity>,
}

/// Laminar (Monaghan eq. 10, h|r| form, one ν) and artificial viscosity (Monaghan 1992) of one pair
/// with a single reciprocal q = 1/((ρ_i + ρ_j) r d), d = r² + 0.01h², instead of four divisions:
/// Π_lam = −C (2ν/(ρ_i+ρ_j)) v·r/(h r) = −(2Cν/h) v·r d q and, for v·r < 0,
/// Π_art = −α c̄ (h v·r/d)/ρ̄ = −2α c̄ h v·r r q. The same sums as the two terms apart, to round-off.
#[derive(Clone, Copy, Debug)]
pub struct SharedViscosity {
    /// 2Cν/h.
    laminar: f64,
    /// 2α c̄ h.
    artificial: f64,
    /// 0.01h².
    eta2: f64,
}

impl SharedViscosity {
    /// The shared form of two terms, when they have one (same ν on both sides, the h|r| form).
    fn of(l: &LaminarViscosity, a: &ArtificialViscosity) -> Option<Self> {
        (l.form == LaminarForm::Laminar && l.nu_i == l.nu_j && l.h == a.h).then(|| SharedViscosity {
            laminar: 2.0 * l.c * l.nu_i / l.h,
            artificial: 2.0 * a.alpha * a.c_mean * a.h,
            eta2: 0.01 * a.h * a.h,
        })
    }
}

impl<D: Dim> Inline<D, D::Vector> for ForceInline {
    type Acc = [D::Vector; 2];
    fn collect(terms: &[Box<dyn PairTerm<D, D::Vector>>]) -> Option<Self> {
        let mut x = ForceInline { laminar: None, artificial: None, shared: None };
        for t in terms {
            match t.inline()? {
                Inlinable::LaminarViscosity(l) if x.laminar.is_none() && x.artificial.is_none() => x.laminar = Some(l),
                Inlinable::ArtificialViscosity(a) if x.artificial.is_none() => x.artificial = Some(a),
                _ => return None,
            }
        }
        if let (Some(l), Some(a)) = (&x.laminar, &x.artificial) {
            x.shared = SharedViscosity::of(l, a);
        }
        (!terms.is_empty()).then_some(x)
    }
    #[inline(always)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, r: f64, fac: f64, acc: &mut [D::Vector; 2]) {
        if let (Some(v), Some(l)) = (&self.shared, &self.laminar) {
            let (rho_i, rho_j) = (s.rho[i], s.rho[j]);
            let d = r * r + v.eta2;
            let q = 1.0 / ((rho_i + rho_j) * r * d);
            let mf = fac * s.m[j];
            let (vl_i, vl_j) = l.velocities(s, i, j);
            let pi_l = -v.laminar * D::dot(vl_i - vl_j, r_ij) * d * q;
            acc[0] -= r_ij * (mf * pi_l);
            let vr = D::dot(s.v[i] - s.v[j], r_ij).min(0.0);
            let pi_a = -v.artificial * vr * r * q;
            acc[1] -= r_ij * (mf * pi_a);
            return;
        }
        if let Some(l) = &self.laminar {
            acc[0] += l.pair(s, i, j, r_ij, r, fac);
        }
        if let Some(a) = &self.artificial {
            acc[1] += a.pair(s, i, j, r_ij, r, fac);
        }
    }
    #[inline(always)]
    fn finish(&self, acc: [D::Vector; 2], out: &mut D::Vector) {
        if self.laminar.is_some() {
            *out += acc[0];
        }
        if self.artificial.is_some() {
            *out += acc[1];
        }
    }
}

/// δ-SPH density diffusion of a rate binding.
#[derive(Clone, Copy, Debug)]
pub struct RateInline<D: Dim> {
    /// The diffusion term.
    pub diffusion: DensityDiffusion<D>,
}

impl<D: Dim> Inline<D, f64> for RateInline<D> {
    type Acc = f64;
    fn collect(terms: &[Box<dyn PairTerm<D, f64>>]) -> Option<Self> {
        match terms {
            [t] => match t.inline()? {
                Inlinable::DensityDiffusion(diffusion) => Some(RateInline { diffusion }),
                _ => None,
            },
            _ => None,
        }
    }
    #[inline(always)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, r: f64, fac: f64, acc: &mut f64) {
        *acc += self.diffusion.pair(s, i, j, r_ij, r, fac);
    }
    #[inline(always)]
    fn finish(&self, acc: f64, out: &mut f64) {
        *out += self.diffusion.scale * acc;
    }
}
