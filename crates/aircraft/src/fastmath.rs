//! Elementary functions to within a few ulp of libm without its calls, for the per-stage and
//! per-step paths: sin/cos by Cody-Waite reduction and Taylor series (the rotor azimuth, the
//! autopilot's attitude terms), atan and atan2 by fdlibm's argument reduction and minimax
//! polynomial (the Euler angles and the autopilot's tilt commands).

/// (sin, cos) of an angle of moderate size (|x| < 1e5; libm beyond) to a few ulp without a
/// libm call (the rotor kernel needs one per call): Cody-Waite reduction by pi/2 with fdlibm's
/// two-part constant, then the Taylor series on [-pi/4, pi/4] through x^17 (sine) and x^18
/// (cosine), truncation below 1e-19, evaluated by Estrin's scheme (a short dependency chain).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= 1e5 {
        return x.sin_cos();
    }
    // pi/2 = PIO2_1 + PIO2_1T, PIO2_1 with 33 significant bits so q PIO2_1 is exact.
    const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
    const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
    // (-1)^k / (2k+1)! and (-1)^k / (2k)! (the factorials are exact in f64 up to 18!).
    const S: [f64; 9] = [
        1.0,
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const C: [f64; 10] = [
        1.0,
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
    ];
    // Round to the nearest quadrant by truncation (no libm call on baseline x86-64).
    let q = (x * std::f64::consts::FRAC_2_PI + 0.5f64.copysign(x)) as i64;
    let qf = q as f64;
    let r = (x - qf * PIO2_1) - qf * PIO2_1T;
    let y = r * r;
    let (y2, y4) = (y * y, y * y * (y * y));
    let y8 = y4 * y4;
    let s03 = (S[0] + S[1] * y) + (S[2] + S[3] * y) * y2;
    let s47 = (S[4] + S[5] * y) + (S[6] + S[7] * y) * y2;
    let s = r * ((s03 + s47 * y4) + S[8] * y8);
    let c03 = (C[0] + C[1] * y) + (C[2] + C[3] * y) * y2;
    let c47 = (C[4] + C[5] * y) + (C[6] + C[7] * y) * y2;
    let c = (c03 + c47 * y4) + (C[8] + C[9] * y) * y8;
    match q & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// fdlibm's atan(x) (s_atan.c, the algorithm of Rust's `libm` crate and of Java's
/// `StrictMath`): reduction to |t| < 7/16 about atan(0.5), atan(1), atan(1.5) or atan(inf)
/// (each split in two words), then an odd minimax polynomial of degree 23; error below one ulp.
#[inline]
pub fn atan(x: f64) -> f64 {
    // fdlibm's constants by their bit patterns (its decimal forms carry more digits than f64).
    const ATAN_HI: [f64; 4] = [
        f64::from_bits(0x3FDD_AC67_0561_BB4F), // atan(0.5)
        f64::from_bits(0x3FE9_21FB_5444_2D18), // atan(1)
        f64::from_bits(0x3FEF_730B_D281_F69B), // atan(1.5)
        f64::from_bits(0x3FF9_21FB_5444_2D18), // atan(inf)
    ];
    const ATAN_LO: [f64; 4] = [
        f64::from_bits(0x3C7A_2B7F_222F_65E2),
        f64::from_bits(0x3C81_A626_3314_5C07),
        f64::from_bits(0x3C70_0788_7AF0_CBBD),
        f64::from_bits(0x3C91_A626_3314_5C07),
    ];
    const AT: [f64; 11] = [
        f64::from_bits(0x3FD5_5555_5555_550D),
        f64::from_bits(0xBFC9_9999_9998_EBC4),
        f64::from_bits(0x3FC2_4924_9200_83FF),
        f64::from_bits(0xBFBC_71C6_FE23_1671),
        f64::from_bits(0x3FB7_45CD_C54C_206E),
        f64::from_bits(0xBFB3_B0F2_AF74_9A6D),
        f64::from_bits(0x3FB1_0D66_A0D0_3D51),
        f64::from_bits(0xBFAD_DE2D_52DE_FD9A),
        f64::from_bits(0x3FA9_7B4B_2476_0DEB),
        f64::from_bits(0xBFA2_B444_2C6A_6C2F),
        f64::from_bits(0x3F90_AD3A_E322_DA11),
    ];
    let ax = x.abs();
    // NaN, |x| >= 2^66 (atan is pi/2 to the last bit) and |x| < 2^-27 (atan is x): libm.
    if !(7.450_580_596_923_828e-9..7.378_697_629_483_821e19).contains(&ax) {
        return x.atan();
    }
    let (id, t) = if ax < 0.4375 {
        (usize::MAX, x)
    } else if ax < 0.6875 {
        (0, (2.0 * ax - 1.0) / (2.0 + ax))
    } else if ax < 1.1875 {
        (1, (ax - 1.0) / (ax + 1.0))
    } else if ax < 2.4375 {
        (2, (ax - 1.5) / (1.0 + 1.5 * ax))
    } else {
        (3, -1.0 / ax)
    };
    let z = t * t;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    if id == usize::MAX {
        return t - t * (s1 + s2);
    }
    let r = ATAN_HI[id] - ((t * (s1 + s2) - ATAN_LO[id]) - t);
    if x < 0.0 {
        -r
    } else {
        r
    }
}

/// atan2(y, x) as fdlibm's e_atan2.c forms it from [`atan`] of |y / x| and pi's two words
/// (error below two ulp); zeros, infinities, NaN and quotients outside [2^-60, 2^60] go to libm.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    // The low word of pi (pi - f64 pi).
    const PI_LO: f64 = f64::from_bits(0x3CA1_A626_3314_5C07);
    let q = (y / x).abs();
    if !((8.673_617_379_884_035e-19..=1.152_921_504_606_847e18).contains(&q) && x.is_finite()) {
        return y.atan2(x);
    }
    let z = atan(q);
    match (x > 0.0, y > 0.0) {
        (true, true) => z,
        (true, false) => -z,
        (false, true) => std::f64::consts::PI - (z - PI_LO),
        (false, false) => (z - PI_LO) - std::f64::consts::PI,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn fast_sin_cos_matches_libm() {
        let mut worst: f64 = 0.0;
        for i in -200_000..=200_000 {
            let x = i as f64 * 1.37e-3 + 1e-7 * (i % 7) as f64;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst < 1e-15, "{worst}");
        for x in [
            0.0,
            std::f64::consts::FRAC_PI_4,
            TAU,
            1e4,
            -3e4,
            2e5,
            f64::NAN,
        ] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                (s - s0).abs() < 1e-14 && (c - c0).abs() < 1e-14 || (x.is_nan() && s.is_nan()),
                "{x}"
            );
        }
    }

    /// |a - b| in units of b's last place.
    fn ulps(a: f64, b: f64) -> f64 {
        let ulp = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / ulp
    }

    #[test]
    fn fast_atan_and_atan2_match_libm_to_two_ulp() {
        let mut worst: f64 = 0.0;
        for i in -200_000..=200_000 {
            // Dense near 0 and the reduction's breakpoints, out to |x| ~ 1e9.
            let u = i as f64 * 5e-5 + 1e-9 * (i % 11) as f64;
            for x in [u, u * u * u * 0.1, 1.0 / (u + 1e-7)] {
                worst = worst.max(ulps(atan(x), x.atan()));
            }
        }
        assert!(worst <= 1.0, "atan: {worst} ulp");
        for x in [
            0.0,
            -0.0,
            1e-300,
            1e-9,
            0.4375,
            0.6875,
            1.1875,
            2.4375,
            1e20,
            f64::INFINITY,
        ] {
            for x in [x, -x] {
                assert!(ulps(atan(x), x.atan()) <= 1.0, "{x}");
            }
        }
        assert!(atan(f64::NAN).is_nan());
        let mut worst: f64 = 0.0;
        for i in 0..=4000 {
            let a = i as f64 * (std::f64::consts::TAU / 4000.0) - std::f64::consts::PI;
            for r in [1e-12, 0.3, 1.0, 7.0, 1e9] {
                let (y, x) = (r * a.sin(), r * a.cos());
                worst = worst.max(ulps(atan2(y, x), y.atan2(x)));
            }
        }
        assert!(worst <= 2.0, "atan2: {worst} ulp");
        let cases = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-300,
            1e300,
            f64::INFINITY,
            -f64::INFINITY,
        ];
        for y in cases {
            for x in cases {
                let (a, b) = (atan2(y, x), y.atan2(x));
                assert!(a.to_bits() == b.to_bits() || ulps(a, b) <= 2.0, "{y} {x}");
            }
            assert!(atan2(y, f64::NAN).is_nan() && atan2(f64::NAN, y).is_nan());
        }
    }
}
