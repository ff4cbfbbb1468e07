//! Colour maps for drawing a field: a sequential one (viridis) for quantities that only grow
//! from zero, and a diverging one (Moreland's cool–warm) for a signed quantity, white at 0.

use serde::{Deserialize, Serialize};

/// A colour map: a value's place in its range, 0 to 1, to a colour.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ColorMap {
    /// Viridis (matplotlib's default): dark blue at the low end, green, yellow at the high end;
    /// perceptually uniform, readable in grey and by colour-blind readers. For speed,
    /// displacement, damage and stress.
    #[default]
    Viridis,
    /// Moreland's cool–warm diverging map: blue at the low end, near white in the middle, red at
    /// the high end. For strain, whose range is made symmetric about 0, so compression is blue
    /// and tension red.
    CoolWarm,
}

/// Viridis at 0, 1/8, ..., 1 (matplotlib's table sampled), linearly interpolated between.
const VIRIDIS: [[f64; 3]; 9] = [
    [68.0, 1.0, 84.0],
    [71.0, 44.0, 122.0],
    [59.0, 81.0, 139.0],
    [44.0, 113.0, 142.0],
    [33.0, 144.0, 141.0],
    [39.0, 173.0, 129.0],
    [92.0, 200.0, 99.0],
    [170.0, 220.0, 50.0],
    [253.0, 231.0, 37.0],
];

/// Moreland's cool–warm map at 0, 1/8, ..., 1 (his published table sampled).
const COOL_WARM: [[f64; 3]; 9] = [
    [59.0, 76.0, 192.0],
    [98.0, 130.0, 234.0],
    [141.0, 176.0, 254.0],
    [184.0, 208.0, 249.0],
    [221.0, 221.0, 221.0],
    [245.0, 196.0, 173.0],
    [244.0, 154.0, 123.0],
    [222.0, 96.0, 77.0],
    [180.0, 4.0, 38.0],
];

impl ColorMap {
    /// The colour at `t` (0 to 1; values outside are taken at the nearer end, NaN at 0).
    ///
    /// ```
    /// use acme_io::ColorMap;
    /// assert_eq!(ColorMap::Viridis.at(0.0), [68, 1, 84]);
    /// assert_eq!(ColorMap::CoolWarm.at(0.5), [221, 221, 221]);
    /// ```
    #[must_use]
    pub fn at(self, t: f64) -> [u8; 3] {
        let table = match self {
            ColorMap::Viridis => &VIRIDIS,
            ColorMap::CoolWarm => &COOL_WARM,
        };
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let x = t * (table.len() - 1) as f64;
        let i = (x.floor() as usize).min(table.len() - 2);
        let f = x - i as f64;
        let (a, b) = (table[i], table[i + 1]);
        [0, 1, 2].map(|k| (a[k] + f * (b[k] - a[k])).round() as u8)
    }
}
