//! Numeric constants: exact rationals and f64 literals.
//!
//! Written by hand rather than taken from `num-rational`: the engine needs overflow to
//! degrade to an f64 literal instead of panicking, and it needs exact-integer floats
//! (spec numbers such as `100.0`) to become rationals so that `0.0` and `1.0` vanish
//! exactly during canonical construction.

use std::cmp::Ordering;
use std::fmt;

/// A numeric constant of the expression language.
///
/// Invariants: a `Rational` has `den > 0` and `gcd(num, den) = 1`; a `Float` is finite,
/// never an integer below 2⁵³ in magnitude (those are `Rational`), and never `-0.0`.
#[derive(Clone, Copy, Debug)]
pub enum Number {
    /// `num / den`, exact.
    Rational { num: i64, den: i64 },
    /// An inexact literal, stored by value.
    Float(f64),
}

impl PartialEq for Number {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Number::Rational { num: a, den: b }, Number::Rational { num: c, den: d }) => {
                a == c && b == d
            }
            (Number::Float(x), Number::Float(y)) => x.to_bits() == y.to_bits(),
            _ => false,
        }
    }
}

impl Eq for Number {}

impl std::hash::Hash for Number {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        match self {
            Number::Rational { num, den } => {
                0u8.hash(state);
                num.hash(state);
                den.hash(state);
            }
            Number::Float(x) => {
                1u8.hash(state);
                x.to_bits().hash(state);
            }
        }
    }
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl Number {
    /// Exact zero.
    pub const ZERO: Number = Number::Rational { num: 0, den: 1 };
    /// Exact one.
    pub const ONE: Number = Number::Rational { num: 1, den: 1 };
    /// Exact minus one.
    pub const MINUS_ONE: Number = Number::Rational { num: -1, den: 1 };

    /// An exact integer.
    pub fn int(n: i64) -> Number {
        Number::Rational { num: n, den: 1 }
    }

    /// The exact rational `num / den`, reduced; `den` must not be zero (a zero
    /// denominator gives NaN, which becomes a float literal).
    pub fn ratio(num: i64, den: i64) -> Number {
        Self::from_i128(num as i128, den as i128)
    }

    fn from_i128(num: i128, den: i128) -> Number {
        if den == 0 {
            return Number::Float(f64::NAN);
        }
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(num), Ok(den)) => Number::Rational { num, den },
            _ => Number::float(n as f64 / d as f64),
        }
    }

    /// An f64 literal; integers of magnitude below 2⁵³ become exact rationals.
    pub fn float(x: f64) -> Number {
        if x.is_finite() && x.fract() == 0.0 && x.abs() < 9_007_199_254_740_992.0 {
            Number::int(x as i64)
        } else {
            Number::Float(x)
        }
    }

    /// The value as f64.
    pub fn to_f64(self) -> f64 {
        match self {
            Number::Rational { num, den } => num as f64 / den as f64,
            Number::Float(x) => x,
        }
    }

    pub fn is_zero(self) -> bool {
        self == Number::ZERO
    }

    pub fn is_one(self) -> bool {
        self == Number::ONE
    }

    /// Strictly negative.
    pub fn is_negative(self) -> bool {
        self.to_f64() < 0.0
    }

    /// `1 / self`; the reciprocal of zero is a NaN literal.
    pub fn recip(self) -> Number {
        match self {
            Number::Rational { num, den } => Self::from_i128(den as i128, num as i128),
            Number::Float(x) => Number::float(1.0 / x),
        }
    }

    /// Integer power, exact for rationals while it fits.
    pub fn powi(self, k: i32) -> Number {
        let mut base = if k < 0 { self.recip() } else { self };
        let mut e = k.unsigned_abs();
        let mut acc = Number::ONE;
        while e > 0 {
            if e & 1 == 1 {
                acc = acc * base;
            }
            base = base * base;
            e >>= 1;
        }
        acc
    }

    /// A total order used only to make canonical forms deterministic.
    pub fn total_cmp(self, other: Number) -> Ordering {
        self.to_f64().total_cmp(&other.to_f64())
    }
}

impl std::ops::Add for Number {
    type Output = Number;
    fn add(self, other: Number) -> Number {
        match (self, other) {
            (Number::Rational { num: a, den: b }, Number::Rational { num: c, den: d }) => {
                Self::from_i128(
                    a as i128 * d as i128 + c as i128 * b as i128,
                    b as i128 * d as i128,
                )
            }
            _ => Number::float(self.to_f64() + other.to_f64()),
        }
    }
}

impl std::ops::Mul for Number {
    type Output = Number;
    fn mul(self, other: Number) -> Number {
        match (self, other) {
            (Number::Rational { num: a, den: b }, Number::Rational { num: c, den: d }) => {
                Self::from_i128(a as i128 * c as i128, b as i128 * d as i128)
            }
            _ => Number::float(self.to_f64() * other.to_f64()),
        }
    }
}

impl std::ops::Neg for Number {
    type Output = Number;
    fn neg(self) -> Number {
        self * Number::MINUS_ONE
    }
}

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Number::Rational { num, den: 1 } => write!(f, "{num}"),
            Number::Rational { num, den } => write!(f, "{num}/{den}"),
            Number::Float(x) => write!(f, "{x:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rationals_reduce_and_overflow_to_floats() {
        assert_eq!(Number::ratio(6, -4), Number::ratio(-3, 2));
        assert_eq!(
            Number::ratio(1, 3) + Number::ratio(1, 6),
            Number::ratio(1, 2)
        );
        let big = Number::int(i64::MAX);
        assert!(matches!(big * big, Number::Float(_)));
        assert_eq!(Number::float(100.0), Number::int(100));
        assert_eq!(Number::float(-0.0), Number::ZERO);
        assert!(matches!(Number::float(9.81), Number::Float(_)));
        assert_eq!(Number::ratio(2, 3).powi(-2), Number::ratio(9, 4));
    }
}
