//! The one place that knows the spatial dimension.
//!
//! Physics code is generic over [`Dim`]; [`D2`] uses glam's `DVec2`, [`D3`] uses `DVec3`. Everything is
//! `f64`: long weakly compressible runs need the accuracy, and momentum stays conserved to round-off.

use glam::{DVec2, DVec3};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial dimension: its vector type and the few operations glam does not share between sizes.
pub trait Dim: Copy + Send + Sync + Debug + 'static {
    /// 2 or 3.
    const N: usize;
    /// `DVec2` or `DVec3`.
    type Vector: Copy
        + Default
        + Debug
        + PartialEq
        + Send
        + Sync
        + Add<Output = Self::Vector>
        + Sub<Output = Self::Vector>
        + Neg<Output = Self::Vector>
        + Mul<f64, Output = Self::Vector>
        + AddAssign
        + SubAssign;

    /// Scalar product.
    fn dot(a: Self::Vector, b: Self::Vector) -> f64;
    /// Component `i` (0 = x).
    fn get(v: Self::Vector, i: usize) -> f64;
    /// Set component `i`.
    fn set(v: &mut Self::Vector, i: usize, value: f64);
    /// Vector from components (extra entries ignored, missing ones zero).
    fn from_slice(s: &[f64]) -> Self::Vector {
        let mut v = Self::Vector::default();
        for (i, &c) in s.iter().take(Self::N).enumerate() {
            Self::set(&mut v, i, c);
        }
        v
    }
    /// Components as a vector of length N.
    fn to_vec(v: Self::Vector) -> Vec<f64> {
        (0..Self::N).map(|i| Self::get(v, i)).collect()
    }
    /// Squared length.
    #[inline]
    fn norm2(v: Self::Vector) -> f64 {
        Self::dot(v, v)
    }
    /// True when every component is finite.
    fn is_finite(v: Self::Vector) -> bool {
        (0..Self::N).all(|i| Self::get(v, i).is_finite())
    }
    /// Component-wise minimum.
    fn min(a: Self::Vector, b: Self::Vector) -> Self::Vector;
    /// Component-wise maximum.
    fn max(a: Self::Vector, b: Self::Vector) -> Self::Vector;
    /// Scalar (2D) or vector (3D) cross product, returned as 3 components (z only in 2D).
    fn cross(a: Self::Vector, b: Self::Vector) -> [f64; 3];
}

/// Two dimensions (x, y).
#[derive(Clone, Copy, Debug)]
pub enum D2 {}
/// Three dimensions (x, y, z).
#[derive(Clone, Copy, Debug)]
pub enum D3 {}

impl Dim for D2 {
    const N: usize = 2;
    type Vector = DVec2;
    #[inline(always)]
    fn dot(a: DVec2, b: DVec2) -> f64 {
        a.x * b.x + a.y * b.y
    }
    #[inline(always)]
    fn get(v: DVec2, i: usize) -> f64 {
        v[i]
    }
    #[inline(always)]
    fn set(v: &mut DVec2, i: usize, value: f64) {
        v[i] = value;
    }
    fn min(a: DVec2, b: DVec2) -> DVec2 {
        a.min(b)
    }
    fn max(a: DVec2, b: DVec2) -> DVec2 {
        a.max(b)
    }
    fn cross(a: DVec2, b: DVec2) -> [f64; 3] {
        [0.0, 0.0, a.x * b.y - a.y * b.x]
    }
}

impl Dim for D3 {
    const N: usize = 3;
    type Vector = DVec3;
    #[inline(always)]
    fn dot(a: DVec3, b: DVec3) -> f64 {
        a.x * b.x + a.y * b.y + a.z * b.z
    }
    #[inline(always)]
    fn get(v: DVec3, i: usize) -> f64 {
        v[i]
    }
    #[inline(always)]
    fn set(v: &mut DVec3, i: usize, value: f64) {
        v[i] = value;
    }
    fn min(a: DVec3, b: DVec3) -> DVec3 {
        a.min(b)
    }
    fn max(a: DVec3, b: DVec3) -> DVec3 {
        a.max(b)
    }
    fn cross(a: DVec3, b: DVec3) -> [f64; 3] {
        a.cross(b).to_array()
    }
}
