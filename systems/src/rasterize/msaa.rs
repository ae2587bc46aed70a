//! Standard multisample positions (D3D11 / Vulkan standard sample locations), in 1/16 pixel
//! relative to the pixel centre, +y down.

pub fn sample_offsets(samples: u32) -> &'static [(i8, i8)] {
    match samples {
        1 => &[(0, 0)],
        2 => &[(4, 4), (-4, -4)],
        4 => &[(-2, -6), (6, -2), (-6, 2), (2, 6)],
        8 => &[(1, -3), (-1, 3), (5, 1), (-3, -5), (-5, 5), (-7, -1), (3, 7), (7, -7)],
        16 => &[
            (1, 1),
            (-1, -3),
            (-3, 2),
            (4, -1),
            (-5, -2),
            (2, 5),
            (5, 3),
            (3, -5),
            (-2, 6),
            (0, -7),
            (-4, -6),
            (-6, 4),
            (-8, 0),
            (7, -4),
            (6, 7),
            (-7, -8),
        ],
        _ => {
            panic!("MSAA sample count must be 1, 2, 4, 8 or 16 (validated at load), got {samples}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_are_distinct_and_inside_the_pixel() {
        for n in [1, 2, 4, 8, 16] {
            let s = sample_offsets(n);
            assert_eq!(s.len(), n as usize);
            for (i, a) in s.iter().enumerate() {
                assert!((-8..8).contains(&a.0) && (-8..8).contains(&a.1));
                assert!(!s[..i].contains(a));
            }
        }
    }
}
