//! Numeric constants: exact rationals (`i64` numerator and denominator, reduced) and IEEE doubles.
//!
//! Exact arithmetic is used while it fits in `i64`; an operation whose exact result would overflow falls
//! back to `f64`, which is what the generated code computes anyway. A float mixed with a rational gives a
//! float, as in SymPy.

use std::cmp::Ordering;
use std::fmt;

/// A numeric constant.
#[derive(Debug, Clone, Copy)]
pub enum Number {
    /// `num/den` in lowest terms with `den > 0`; integers have `den == 1`.
    Rational(i64, i64),
    /// An IEEE double.
    Float(f64),
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Number {
    /// The integer `n`.
    pub const fn int(n: i64) -> Number {
        Number::Rational(n, 1)
    }

    /// Zero.
    pub const ZERO: Number = Number::Rational(0, 1);
    /// One.
    pub const ONE: Number = Number::Rational(1, 1);
    /// Minus one.
    pub const MINUS_ONE: Number = Number::Rational(-1, 1);
    /// One half.
    pub const HALF: Number = Number::Rational(1, 2);

    /// The reduced rational `num/den`, or `None` when `den == 0`. Falls back to a float if the reduced
    /// form does not fit in `i64`.
    pub fn rational(num: i64, den: i64) -> Option<Number> {
        if den == 0 {
            return None;
        }
        Some(Self::from_i128(i128::from(num), i128::from(den)))
    }

    fn from_i128(num: i128, den: i128) -> Number {
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Number::Rational(n, d),
            _ => Number::Float(num as f64 / den as f64),
        }
    }

    /// The value as an `f64` (rationals rounded once: `num as f64 / den as f64`, exact for the
    /// integers and dyadic fractions that occur in practice).
    pub fn to_f64(self) -> f64 {
        match self {
            Number::Rational(n, 1) => n as f64,
            Number::Rational(n, d) => n as f64 / d as f64,
            Number::Float(x) => x,
        }
    }

    /// True for the exact zero and for float zeros.
    pub fn is_zero(self) -> bool {
        match self {
            Number::Rational(n, _) => n == 0,
            Number::Float(x) => x == 0.0,
        }
    }

    /// True for the exact one and for the float `1.0`.
    pub fn is_one(self) -> bool {
        match self {
            Number::Rational(n, d) => n == 1 && d == 1,
            Number::Float(x) => x == 1.0,
        }
    }

    /// The integer value, if this is an exact integer.
    pub fn as_integer(self) -> Option<i64> {
        match self {
            Number::Rational(n, 1) => Some(n),
            _ => None,
        }
    }

    /// True if negative (floats: strictly below zero).
    pub fn is_negative(self) -> bool {
        match self {
            Number::Rational(n, _) => n < 0,
            Number::Float(x) => x < 0.0,
        }
    }

    /// `self + other`.
    fn sum_with(self, other: Number) -> Number {
        match (self, other) {
            (Number::Rational(a, b), Number::Rational(c, d)) => {
                let (a, b, c, d) = (i128::from(a), i128::from(b), i128::from(c), i128::from(d));
                Self::from_i128(a * d + c * b, b * d)
            }
            _ => Number::Float(self.to_f64() + other.to_f64()),
        }
    }

    /// `self * other`.
    fn product_with(self, other: Number) -> Number {
        match (self, other) {
            (Number::Rational(a, b), Number::Rational(c, d)) => {
                let (a, b, c, d) = (i128::from(a), i128::from(b), i128::from(c), i128::from(d));
                Self::from_i128(a * c, b * d)
            }
            _ => Number::Float(self.to_f64() * other.to_f64()),
        }
    }

    /// `1/self`, or `None` for an exact zero (a float zero gives an infinity, as IEEE does).
    pub fn recip(self) -> Option<Number> {
        match self {
            Number::Rational(0, _) => None,
            Number::Rational(a, b) => Some(Self::from_i128(i128::from(b), i128::from(a))),
            Number::Float(x) => Some(Number::Float(1.0 / x)),
        }
    }

    /// `self^exp` when the result is representable exactly or `self` is a float; `None` when it
    /// would be irrational (e.g. `2^(1/2)`) or undefined (`0^-1`), so the power stays symbolic.
    pub fn pow(self, exp: Number) -> Option<Number> {
        match (self, exp) {
            (Number::Rational(..), Number::Rational(e, 1)) => {
                let base = if e < 0 { self.recip()? } else { self };
                let mut acc = Number::ONE;
                let mut sq = base;
                let mut k = e.unsigned_abs();
                while k > 0 {
                    if k & 1 == 1 {
                        acc = acc * sq;
                        if matches!(acc, Number::Float(_)) {
                            return Some(Number::Float(self.to_f64().powf(exp.to_f64())));
                        }
                    }
                    k >>= 1;
                    if k > 0 {
                        sq = sq * sq;
                    }
                }
                Some(acc)
            }
            (Number::Rational(..), Number::Rational(..)) => None,
            (Number::Float(x), Number::Rational(e, 1)) if i32::try_from(e).is_ok() => {
                Some(Number::Float(x.powi(e as i32)))
            }
            _ => Some(Number::Float(self.to_f64().powf(exp.to_f64()))),
        }
    }

    /// A total order used for canonical sorting: numeric value, then floats after rationals.
    pub fn total_cmp(self, other: Number) -> Ordering {
        self.to_f64().total_cmp(&other.to_f64()).then_with(|| {
            let tag = |n: Number| matches!(n, Number::Float(_)) as u8;
            tag(self).cmp(&tag(other))
        })
    }
}

impl std::ops::Add for Number {
    type Output = Number;
    /// Exact for rationals (float on overflow), IEEE otherwise.
    fn add(self, other: Number) -> Number {
        self.sum_with(other)
    }
}

impl std::ops::Mul for Number {
    type Output = Number;
    /// Exact for rationals (float on overflow), IEEE otherwise.
    fn mul(self, other: Number) -> Number {
        self.product_with(other)
    }
}

impl std::ops::Neg for Number {
    type Output = Number;
    fn neg(self) -> Number {
        self * Number::MINUS_ONE
    }
}

impl PartialEq for Number {
    /// Structural equality: `1` and `1.0` differ; floats compare by bit pattern.
    fn eq(&self, other: &Number) -> bool {
        match (self, other) {
            (Number::Rational(a, b), Number::Rational(c, d)) => a == c && b == d,
            (Number::Float(x), Number::Float(y)) => x.to_bits() == y.to_bits(),
            _ => false,
        }
    }
}
impl Eq for Number {}

impl std::hash::Hash for Number {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        match *self {
            Number::Rational(a, b) => {
                state.write_u8(0);
                state.write_u64(a as u64);
                state.write_u64(b as u64);
            }
            Number::Float(x) => {
                state.write_u8(1);
                state.write_u64(x.to_bits());
            }
        }
    }
}

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Number::Rational(n, 1) => write!(f, "{n}"),
            Number::Rational(n, d) => write!(f, "{n}/{d}"),
            Number::Float(x) if x.is_finite() && x == x.trunc() && x.abs() < 1e16 => {
                write!(f, "{x:.1}")
            }
            Number::Float(x) => write!(f, "{x:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_rational_arithmetic_reduces() {
        let a = Number::rational(2, 4).unwrap();
        assert_eq!(a, Number::HALF);
        assert_eq!(Number::rational(1, -3).unwrap(), Number::Rational(-1, 3));
        assert_eq!(a + Number::rational(1, 3).unwrap(), Number::Rational(5, 6));
        assert_eq!(a * Number::int(4), Number::int(2));
        assert_eq!(Number::rational(1, 0), None);
    }

    #[test]
    fn powers_fold_exactly_or_decline() {
        assert_eq!(
            Number::rational(2, 3).unwrap().pow(Number::int(-2)),
            Some(Number::Rational(9, 4))
        );
        assert_eq!(Number::int(2).pow(Number::HALF), None);
        assert_eq!(Number::ZERO.pow(Number::int(-1)), None);
        assert_eq!(
            Number::Float(2.0).pow(Number::HALF),
            Some(Number::Float(2f64.sqrt()))
        );
    }

    #[test]
    fn overflow_falls_back_to_float() {
        // 2^62 * 4 overflows i64; the product must become the (exact here) float 2^64.
        let big = Number::int(1 << 62);
        assert_eq!(big * Number::int(4), Number::Float(2f64.powi(64)));
    }
}
