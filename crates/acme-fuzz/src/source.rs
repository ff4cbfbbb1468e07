//! Where inputs come from: a stream of bytes (proptest's, or a seeded generator's) read as the
//! numbers, lengths and choices of an input. The same bytes always give the same input.

use acme_shape::{Real, Vector, Vector2};

/// Numbers that break naive code: signed zeros, non-finite values, the extremes of `f64`, the
/// limits of acme-shape's geometry range on both sides, and ordinary values.
pub const SPECIALS: [Real; 40] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    2.0,
    3.0,
    Real::NAN,
    Real::INFINITY,
    Real::NEG_INFINITY,
    Real::MAX,
    -Real::MAX,
    Real::MIN_POSITIVE,
    5e-324,
    -5e-324,
    Real::EPSILON,
    1e300,
    -1e300,
    1e-300,
    -1e-300,
    1e-20,
    1e20,
    -1e20,
    1e-50,
    1e50,
    1.000_000_1e50,
    0.999_999_9e-50,
    1e-100,
    1e100,
    1e154,
    1e-154,
    1.9e14,
    1e15,
    1e-15,
    1e-10,
    1e10,
    4294967296.0,
    2147483648.0,
    1e6,
    1e-6,
];

enum Stream {
    Bytes(Vec<u8>, usize),
    Rng(u64),
}

/// A stream of choices. [`Source::from_seed`] never runs dry; [`Source::from_bytes`] reads
/// zeros once its bytes are used up (so every byte string is a complete input).
pub struct Source {
    stream: Stream,
}

impl Source {
    /// Choices read from `bytes` (proptest's inputs).
    #[must_use]
    pub fn from_bytes(bytes: &[u8]) -> Self {
        Self {
            stream: Stream::Bytes(bytes.to_vec(), 0),
        }
    }

    /// Choices drawn from a splitmix64 generator seeded with `seed` (the driver's inputs).
    #[must_use]
    pub fn from_seed(seed: u64) -> Self {
        Self {
            stream: Stream::Rng(seed),
        }
    }

    /// The next 64 random bits.
    pub fn u64(&mut self) -> u64 {
        match &mut self.stream {
            Stream::Bytes(b, pos) => {
                let mut x = [0u8; 8];
                for byte in &mut x {
                    *byte = b.get(*pos).copied().unwrap_or(0);
                    *pos += 1;
                }
                u64::from_le_bytes(x)
            }
            Stream::Rng(state) => {
                *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = *state;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                z ^ (z >> 31)
            }
        }
    }

    /// Uniform in `0..n` (0 for n = 0).
    pub fn below(&mut self, n: u64) -> u64 {
        if n == 0 { 0 } else { self.u64() % n }
    }

    /// Uniform in `0..n` as a `usize`.
    pub fn index(&mut self, n: usize) -> usize {
        self.below(n as u64) as usize
    }

    /// True with probability `num / den`.
    pub fn chance(&mut self, num: u64, den: u64) -> bool {
        self.below(den) < num
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> Real {
        (self.u64() >> 11) as Real / (1u64 << 53) as Real
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: Real, hi: Real) -> Real {
        lo + (hi - lo) * self.unit()
    }

    /// One of `items`.
    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.index(items.len())]
    }

    /// Any number: a special one, random bits, a random magnitude over the whole range of
    /// `f64`, or an ordinary value.
    pub fn float(&mut self) -> Real {
        match self.below(8) {
            0 | 1 => self.pick(&SPECIALS),
            2 => Real::from_bits(self.u64()),
            3 => {
                let sign = if self.chance(1, 2) { -1.0 } else { 1.0 };
                sign * 10f64.powf(self.uniform(-320.0, 308.0))
            }
            _ => self.uniform(-10.0, 10.0),
        }
    }

    /// A coordinate: usually in [−3, 3), sometimes anything.
    pub fn coord(&mut self) -> Real {
        if self.chance(1, 12) {
            self.float()
        } else {
            self.uniform(-3.0, 3.0)
        }
    }

    /// A length: usually 0.03 to 10 (log-uniform), sometimes anything.
    pub fn length(&mut self) -> Real {
        if self.chance(1, 10) {
            self.float()
        } else {
            10f64.powf(self.uniform(-1.5, 1.0))
        }
    }

    /// A scale factor for a whole shape: usually 1, sometimes 10^±60 or anything.
    pub fn scale(&mut self) -> Real {
        match self.below(16) {
            0 => self.float(),
            1 | 2 => 10f64.powf(self.uniform(-60.0, 60.0)),
            _ => 1.0,
        }
    }

    /// A NURBS weight: usually 0.3 to 3, sometimes 10^±16 or anything.
    pub fn weight(&mut self) -> Real {
        match self.below(12) {
            0 | 1 => self.float(),
            2 => 10f64.powf(self.uniform(-16.0, 16.0)),
            _ => self.uniform(0.3, 3.0),
        }
    }

    /// A count: usually `0..=typical`, sometimes huge.
    pub fn count(&mut self, typical: usize) -> usize {
        if self.chance(1, 40) {
            self.pick(&[0, 1, 1 << 20, 1 << 31, 1 << 32, 1 << 40, usize::MAX])
        } else {
            self.index(typical + 1)
        }
    }

    /// Cells across for a rasterisation: usually 1 to 32, sometimes none, up to 600 or huge.
    pub fn cells(&mut self) -> usize {
        match self.below(24) {
            0 => 0,
            1 => self.pick(&[2000, 1290, 100_000, 1 << 16, 1 << 31, usize::MAX]),
            2 => 32 + self.index(568),
            _ => 1 + self.index(32),
        }
    }

    /// A point in the plane of [`Source::coord`]s.
    pub fn point2(&mut self) -> Vector2 {
        Vector2::new(self.coord(), self.coord())
    }

    /// A point in space of [`Source::coord`]s.
    pub fn point3(&mut self) -> Vector {
        Vector::new(self.coord(), self.coord(), self.coord())
    }

    /// A vector of [`Source::float`]s, sometimes zero.
    pub fn any_vector(&mut self) -> Vector {
        if self.chance(1, 3) {
            Vector::ZERO
        } else {
            Vector::new(self.float(), self.float(), self.float())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_bytes_run_dry_into_zeros() {
        let (mut a, mut b) = (Source::from_seed(7), Source::from_seed(7));
        for _ in 0..100 {
            assert_eq!(a.u64(), b.u64());
        }
        let mut s = Source::from_bytes(&[1, 0, 0, 0, 0, 0, 0, 0, 9]);
        assert_eq!(s.u64(), 1);
        assert_eq!(s.u64(), 9);
        assert_eq!(s.u64(), 0);
        assert_eq!(s.below(0), 0);
    }
}
