//! [`F4`]: four `f64` lanes (one per wheel) with element-wise arithmetic.
//!
//! Every operation is a loop over the four lanes, which the compiler turns into two SSE2
//! instructions (the x86_64 baseline), so code written with `F4` evaluates the four wheels side
//! by side without `unsafe` or target-specific intrinsics. Comparisons give a [`M4`] lane mask
//! for branch-free selection.

use std::ops::{Add, AddAssign, BitXor, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// Four `f64` values, one per wheel (fl, fr, rl, rr) or any other four independent lanes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct F4(pub [f64; 4]);

/// A lane mask: all ones (true) or all zeros (false) per lane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct M4(pub [u64; 4]);

/// The raw bits of four `f64` lanes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct U4(pub [u64; 4]);

impl F4 {
    /// The same value in every lane.
    #[inline(always)]
    pub const fn splat(v: f64) -> F4 {
        F4([v; 4])
    }

    /// `f` of every lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> F4 {
        F4(self.0.map(f))
    }

    /// `f` of every pair of lanes.
    #[inline(always)]
    pub fn zip(self, other: F4, f: impl Fn(f64, f64) -> f64) -> F4 {
        F4(std::array::from_fn(|i| f(self.0[i], other.0[i])))
    }

    /// |x|.
    #[inline(always)]
    pub fn abs(self) -> F4 {
        self.map(f64::abs)
    }

    /// √x.
    #[inline(always)]
    pub fn sqrt(self) -> F4 {
        self.map(f64::sqrt)
    }

    /// The smaller of the two lanes (the second if either is NaN, as the SSE2 instruction).
    #[inline(always)]
    pub fn min(self, other: F4) -> F4 {
        self.zip(other, |a, b| if a < b { a } else { b })
    }

    /// The larger of the two lanes (the second if either is NaN, as the SSE2 instruction).
    #[inline(always)]
    pub fn max(self, other: F4) -> F4 {
        self.zip(other, |a, b| if a > b { a } else { b })
    }

    /// The magnitude of `self` with the sign of `sign`.
    #[inline(always)]
    pub fn copysign(self, sign: F4) -> F4 {
        self.zip(sign, f64::copysign)
    }

    /// Lane mask of `self < other`.
    #[inline(always)]
    pub fn lt(self, other: F4) -> M4 {
        M4(std::array::from_fn(|i| mask(self.0[i] < other.0[i])))
    }

    /// Lane mask of `self > other`.
    #[inline(always)]
    pub fn gt(self, other: F4) -> M4 {
        M4(std::array::from_fn(|i| mask(self.0[i] > other.0[i])))
    }

    /// Lane mask of `self <= other`.
    #[inline(always)]
    pub fn le(self, other: F4) -> M4 {
        M4(std::array::from_fn(|i| mask(self.0[i] <= other.0[i])))
    }

    /// The bits of every lane.
    #[inline(always)]
    pub fn to_bits(self) -> U4 {
        U4(self.0.map(f64::to_bits))
    }

    /// Lanes from their bits.
    #[inline(always)]
    pub fn from_bits(bits: U4) -> F4 {
        F4(bits.0.map(f64::from_bits))
    }

    /// Sum of the lanes as (l0 + l1) + (l2 + l3): left/right pairs first, so that mirrored
    /// wheels give exactly mirrored sums.
    #[inline(always)]
    pub fn pair_sum(self) -> f64 {
        let [a, b, c, d] = self.0;
        (a + b) + (c + d)
    }
}

/// All-ones if `cond`, else zero.
#[inline(always)]
fn mask(cond: bool) -> u64 {
    0u64.wrapping_sub(cond as u64)
}

impl M4 {
    /// `a` where the mask is set, else `b`.
    #[inline(always)]
    pub fn select(self, a: F4, b: F4) -> F4 {
        F4(std::array::from_fn(|i| {
            let m = self.0[i];
            f64::from_bits((a.0[i].to_bits() & m) | (b.0[i].to_bits() & !m))
        }))
    }

    /// `a` where the mask is set, else 0.
    #[inline(always)]
    pub fn and(self, a: F4) -> F4 {
        F4(std::array::from_fn(|i| {
            f64::from_bits(a.0[i].to_bits() & self.0[i])
        }))
    }

    /// The complement of the mask.
    #[inline(always)]
    pub fn map_not(self) -> M4 {
        M4(self.0.map(|m| !m))
    }

    /// Whether every lane is set.
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.iter().fold(!0, |acc, &m| acc & m) == !0
    }

    /// Whether any lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(0, |acc, &m| acc | m) != 0
    }
}

impl U4 {
    /// The same bits in every lane.
    #[inline(always)]
    pub const fn splat(v: u64) -> U4 {
        U4([v; 4])
    }

    /// Lane-wise `self & other`.
    #[inline(always)]
    pub fn and(self, other: U4) -> U4 {
        U4(std::array::from_fn(|i| self.0[i] & other.0[i]))
    }

    /// Lane-wise wrapping `self + other`.
    #[inline(always)]
    pub fn wrapping_add(self, other: U4) -> U4 {
        U4(std::array::from_fn(|i| self.0[i].wrapping_add(other.0[i])))
    }

    /// Lane-wise `self << shift`.
    #[inline(always)]
    pub fn shift_left(self, shift: u32) -> U4 {
        U4(self.0.map(|v| v << shift))
    }
}

impl BitXor for U4 {
    type Output = U4;
    #[inline(always)]
    fn bitxor(self, other: U4) -> U4 {
        U4(std::array::from_fn(|i| self.0[i] ^ other.0[i]))
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident, $assign_trait:ident, $assign:ident, $op:tt) => {
        impl $trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, other: F4) -> F4 {
                F4(std::array::from_fn(|i| self.0[i] $op other.0[i]))
            }
        }
        impl $trait<f64> for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, other: f64) -> F4 {
                F4(self.0.map(|v| v $op other))
            }
        }
        impl $trait<F4> for f64 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, other: F4) -> F4 {
                F4(other.0.map(|v| self $op v))
            }
        }
        impl $assign_trait for F4 {
            #[inline(always)]
            fn $assign(&mut self, other: F4) {
                *self = *self $op other;
            }
        }
    };
}

binary!(Add, add, AddAssign, add_assign, +);
binary!(Sub, sub, SubAssign, sub_assign, -);
binary!(Mul, mul, MulAssign, mul_assign, *);

impl Div for F4 {
    type Output = F4;
    #[inline(always)]
    fn div(self, other: F4) -> F4 {
        F4(std::array::from_fn(|i| self.0[i] / other.0[i]))
    }
}

impl Div<f64> for F4 {
    type Output = F4;
    #[inline(always)]
    fn div(self, other: f64) -> F4 {
        F4(self.0.map(|v| v / other))
    }
}

impl Div<F4> for f64 {
    type Output = F4;
    #[inline(always)]
    fn div(self, other: F4) -> F4 {
        F4(other.0.map(|v| self / v))
    }
}

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        F4(self.0.map(|v| -v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_arithmetic_and_masks() {
        let a = F4([1.0, -2.0, 3.0, -4.0]);
        let b = F4::splat(2.0);
        assert_eq!(a + b, F4([3.0, 0.0, 5.0, -2.0]));
        assert_eq!(1.0 - a, F4([0.0, 3.0, -2.0, 5.0]));
        assert_eq!(a / b, F4([0.5, -1.0, 1.5, -2.0]));
        assert_eq!(a.abs().min(b), F4([1.0, 2.0, 2.0, 2.0]));
        assert_eq!(a.max(F4::splat(0.0)), F4([1.0, 0.0, 3.0, 0.0]));
        assert_eq!(a.gt(F4::splat(0.0)).select(a, b), F4([1.0, 2.0, 3.0, 2.0]));
        assert_eq!(a.lt(F4::splat(0.0)).and(a), F4([0.0, -2.0, 0.0, -4.0]));
        assert!(a.lt(F4::splat(-3.0)).any());
        assert!(!a.le(F4::splat(-5.0)).any());
        assert_eq!(b.copysign(a), F4([2.0, -2.0, 2.0, -2.0]));
        assert_eq!(a.pair_sum(), -2.0);
    }
}
