//! Wrap modes: how a texel coordinate outside the image finds a texel (glTF's samplers'
//! `wrapS` / `wrapT`: repeat, clamp-to-edge, mirrored repeat), per axis.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum WrapMode {
    /// Tiles the image: texel i is i mod n.
    #[default]
    Repeat,
    /// The edge texel extends outwards.
    Clamp,
    /// Tiles the image flipped every other period: 0..n-1, n-1..0, 0..n-1, …
    MirroredRepeat,
}

impl WrapMode {
    /// The texel inside [0, n) that integer coordinate `i` reads. Precondition: n ≥ 1.
    pub fn resolve(self, i: i64, n: u32) -> u32 {
        debug_assert!(n >= 1);
        let n = n as i64;
        let inside = match self {
            WrapMode::Repeat => i.rem_euclid(n),
            WrapMode::Clamp => i.clamp(0, n - 1),
            WrapMode::MirroredRepeat => {
                let m = i.rem_euclid(2 * n);
                if m < n { m } else { 2 * n - 1 - m }
            }
        };
        inside as u32
    }
}

/// The wrap modes of both axes (u across, v down).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Wrap {
    pub u: WrapMode,
    pub v: WrapMode,
}

impl Wrap {
    pub const fn both(mode: WrapMode) -> Wrap {
        Wrap { u: mode, v: mode }
    }
}

#[cfg(test)]
mod tests {
    use super::WrapMode::*;

    #[test]
    fn coordinates_resolve_per_mode() {
        let n = 3;
        let seen = |m: super::WrapMode| (-4..7).map(|i| m.resolve(i, n)).collect::<Vec<_>>();
        assert_eq!(seen(Repeat), [2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0]);
        assert_eq!(seen(Clamp), [0, 0, 0, 0, 0, 1, 2, 2, 2, 2, 2]);
        assert_eq!(seen(MirroredRepeat), [2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0]);
        // A one-texel image reads its texel from anywhere.
        for m in [Repeat, Clamp, MirroredRepeat] {
            assert!((-5..5).all(|i| m.resolve(i, 1) == 0));
        }
    }
}
