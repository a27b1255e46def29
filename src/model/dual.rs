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

/// A value with its gradient with respect to four independent variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct D4 {
    pub v: f64,
    pub d: [f64; 4],
}

impl D4 {
    /// The k-th independent variable with value v.
    pub fn var(v: f64, k: usize) -> D4 {
        let mut d = [0.0; 4];
        d[k] = 1.0;
        D4 { v, d }
    }
    #[inline]
    fn map(self, v: f64, dv: f64) -> D4 {
        D4 { v, d: [self.d[0] * dv, self.d[1] * dv, self.d[2] * dv, self.d[3] * dv] }
    }
}

impl Add for D4 {
    type Output = D4;
    #[inline]
    fn add(self, o: D4) -> D4 {
        D4 { v: self.v + o.v, d: [self.d[0] + o.d[0], self.d[1] + o.d[1], self.d[2] + o.d[2], self.d[3] + o.d[3]] }
    }
}
impl Sub for D4 {
    type Output = D4;
    #[inline]
    fn sub(self, o: D4) -> D4 {
        D4 { v: self.v - o.v, d: [self.d[0] - o.d[0], self.d[1] - o.d[1], self.d[2] - o.d[2], self.d[3] - o.d[3]] }
    }
}
impl Mul for D4 {
    type Output = D4;
    #[inline]
    fn mul(self, o: D4) -> D4 {
        let (a, b) = (self.v, o.v);
        D4 {
            v: a * b,
            d: [
                self.d[0] * b + a * o.d[0],
                self.d[1] * b + a * o.d[1],
                self.d[2] * b + a * o.d[2],
                self.d[3] * b + a * o.d[3],
            ],
        }
    }
}
impl Div for D4 {
    type Output = D4;
    #[inline]
    fn div(self, o: D4) -> D4 {
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        D4 {
            v: q,
            d: [
                (self.d[0] - q * o.d[0]) * inv,
                (self.d[1] - q * o.d[1]) * inv,
                (self.d[2] - q * o.d[2]) * inv,
                (self.d[3] - q * o.d[3]) * inv,
            ],
        }
    }
}
impl Neg for D4 {
    type Output = D4;
    #[inline]
    fn neg(self) -> D4 {
        D4 { v: -self.v, d: [-self.d[0], -self.d[1], -self.d[2], -self.d[3]] }
    }
}
impl Add<f64> for D4 {
    type Output = D4;
    #[inline]
    fn add(self, o: f64) -> D4 {
        D4 { v: self.v + o, d: self.d }
    }
}
impl Sub<f64> for D4 {
    type Output = D4;
    #[inline]
    fn sub(self, o: f64) -> D4 {
        D4 { v: self.v - o, d: self.d }
    }
}
impl Mul<f64> for D4 {
    type Output = D4;
    #[inline]
    fn mul(self, o: f64) -> D4 {
        self.map(self.v * o, o)
    }
}
impl Div<f64> for D4 {
    type Output = D4;
    #[inline]
    fn div(self, o: f64) -> D4 {
        self.map(self.v / o, 1.0 / o)
    }
}

impl Scalar for D4 {
    #[inline]
    fn cst(v: f64) -> Self {
        D4 { v, d: [0.0; 4] }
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
