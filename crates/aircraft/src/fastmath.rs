//! Elementary functions to within a few ulp of libm without its calls, for the per-stage
//! paths: sin/cos by Cody-Waite reduction and Taylor series (the rotor azimuth).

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
}
