//! Forward-mode dual numbers with four derivative slots, so that one generic
//! implementation of the blade equations F(ψ, y) gives both F and its exact Jacobian
//! ∂F/∂y (the four state components). The hand-derived partials of docs/model.md §4 and
//! finite differences are the test oracles (tests/model.rs).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The operations the blade equations need, for f64 and for [`D4`].
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    fn cst(v: f64) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    /// (sin, cos) from one elementary call.
    fn sin_cos(self) -> (Self, Self);
    fn value(self) -> f64;
}

impl Scalar for f64 {
    #[inline]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline]
    fn value(self) -> f64 {
        self
    }
}

/// A value with its gradient with respect to K independent variables: four for the blade
/// states, seven when the three inflow states join them (docs/inflow.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const K: usize> {
    pub v: f64,
    pub d: [f64; K],
}

/// The blade's own Jacobian: the four states y = [β, ζ, β′, ζ′].
pub type D4 = Dual<4>;
/// Blade states and the inflow states ν = (ν0, νs, νc).
pub type D7 = Dual<7>;

impl<const K: usize> Dual<K> {
    /// The k-th independent variable with value v.
    pub fn var(v: f64, k: usize) -> Self {
        let mut d = [0.0; K];
        d[k] = 1.0;
        Dual { v, d }
    }
    #[inline]
    fn map(self, v: f64, dv: f64) -> Self {
        Dual { v, d: std::array::from_fn(|i| self.d[i] * dv) }
    }
}

impl<const K: usize> Add for Dual<K> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Dual { v: self.v + o.v, d: std::array::from_fn(|i| self.d[i] + o.d[i]) }
    }
}
impl<const K: usize> Sub for Dual<K> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Dual { v: self.v - o.v, d: std::array::from_fn(|i| self.d[i] - o.d[i]) }
    }
}
impl<const K: usize> Mul for Dual<K> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let (a, b) = (self.v, o.v);
        Dual { v: a * b, d: std::array::from_fn(|i| self.d[i] * b + a * o.d[i]) }
    }
}
impl<const K: usize> Div for Dual<K> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        Dual { v: q, d: std::array::from_fn(|i| (self.d[i] - q * o.d[i]) * inv) }
    }
}
impl<const K: usize> Neg for Dual<K> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual { v: -self.v, d: std::array::from_fn(|i| -self.d[i]) }
    }
}
impl<const K: usize> Add<f64> for Dual<K> {
    type Output = Self;
    #[inline]
    fn add(self, o: f64) -> Self {
        Dual { v: self.v + o, d: self.d }
    }
}
impl<const K: usize> Sub<f64> for Dual<K> {
    type Output = Self;
    #[inline]
    fn sub(self, o: f64) -> Self {
        Dual { v: self.v - o, d: self.d }
    }
}
impl<const K: usize> Mul<f64> for Dual<K> {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        self.map(self.v * o, o)
    }
}
impl<const K: usize> Div<f64> for Dual<K> {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        self.map(self.v / o, 1.0 / o)
    }
}

impl<const K: usize> Scalar for Dual<K> {
    #[inline]
    fn cst(v: f64) -> Self {
        Dual { v, d: [0.0; K] }
    }
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.map(s, c)
    }
    #[inline]
    fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.map(c, -s)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.map(s, c), self.map(c, -s))
    }
    #[inline]
    fn value(self) -> f64 {
        self.v
    }
}
