//! The side of the track, and a pair of values, one per side: the one `Side` and the one
//! `Sides<T>` of the workspace (the vehicle, the wheelset mesh, the track, the stability
//! model).

use serde::{Deserialize, Serialize};

/// Which side of the track.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The high (outer) rail, y > 0 side; the paper's L.
    High,
    /// The low (inner) rail; the paper's R.
    Low,
}

impl Side {
    /// σ = +1 for the high side, −1 for the low side: the sign of y on that side.
    pub fn sign(self) -> f64 {
        match self {
            Side::High => 1.0,
            Side::Low => -1.0,
        }
    }

    /// Both sides, high first.
    pub const BOTH: [Side; 2] = [Side::High, Side::Low];
}

/// A high/low pair.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Sides<T> {
    /// The value on the high side.
    pub high: T,
    /// The value on the low side.
    pub low: T,
}

impl<T> Sides<T> {
    /// The pair of `high` and `low`.
    pub fn new(high: T, low: T) -> Self {
        Sides { high, low }
    }

    /// The pair of `f(Side::High)` and `f(Side::Low)`.
    pub fn from_fn(mut f: impl FnMut(Side) -> T) -> Self {
        Sides {
            high: f(Side::High),
            low: f(Side::Low),
        }
    }

    /// `f` applied to each side's value.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> Sides<U> {
        Sides {
            high: f(self.high),
            low: f(self.low),
        }
    }

    /// The pair of references.
    pub fn as_ref(&self) -> Sides<&T> {
        Sides {
            high: &self.high,
            low: &self.low,
        }
    }

    /// (side, value), high first.
    pub fn iter(&self) -> impl Iterator<Item = (Side, &T)> {
        [(Side::High, &self.high), (Side::Low, &self.low)].into_iter()
    }

    /// `[high, low]`.
    pub fn into_array(self) -> [T; 2] {
        [self.high, self.low]
    }
}

impl<T> std::ops::Index<Side> for Sides<T> {
    type Output = T;
    fn index(&self, side: Side) -> &T {
        match side {
            Side::High => &self.high,
            Side::Low => &self.low,
        }
    }
}

impl<T> std::ops::IndexMut<Side> for Sides<T> {
    fn index_mut(&mut self, side: Side) -> &mut T {
        match side {
            Side::High => &mut self.high,
            Side::Low => &mut self.low,
        }
    }
}

impl<T> From<[T; 2]> for Sides<T> {
    /// `[high, low]`.
    fn from([high, low]: [T; 2]) -> Self {
        Sides { high, low }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pair_indexes_maps_and_iterates_high_first() {
        let mut pair = Sides::from([1.0, -2.0]);
        assert_eq!(pair[Side::High], 1.0);
        pair[Side::Low] = -3.0;
        assert_eq!(pair.map(|v| v * 2.0), Sides::new(2.0, -6.0));
        let sides: Vec<(Side, f64)> = pair.iter().map(|(s, &v)| (s, v)).collect();
        assert_eq!(sides, vec![(Side::High, 1.0), (Side::Low, -3.0)]);
        assert_eq!(Sides::from_fn(Side::sign).into_array(), [1.0, -1.0]);
        assert_eq!(
            serde_json::to_string(&Sides::new(Side::High, Side::Low)).unwrap(),
            r#"{"high":"high","low":"low"}"#
        );
    }
}
