//! Short Taylor series for the small arguments of the tire and contact equations.
//!
//! The Magic Formula calls the arc tangent, sine and cosine some twenty times per tire
//! evaluation, at every integrator stage of every tire, and many of those arguments are near
//! zero: the slip ratio while cornering, the small shifts SHxα and SHyκ of the combined-slip
//! normalisers, the slip angle and camber themselves. There a handful of multiply-adds give
//! the library's double to the last bits at a fraction of its cost. Each function sums its
//! series only inside a range where the first omitted term is below 10⁻¹⁶ of the result,
//! and calls the library outside it.

/// Largest |z| for which [`atan_mf`] sums its Taylor series instead of calling the library:
/// the first omitted term, z¹⁵/15, is then below 7·10⁻¹⁷, i.e. the sum is exact to the last
/// bits of a double.
pub const SERIES_MAX_ATAN: f64 = 0.1;
/// Largest |x| for which [`sin_mf`] and [`cos_mf`] sum their series (first omitted terms
/// x¹³/13! and x¹⁴/14!, below 2·10⁻¹⁹).
pub const SERIES_MAX_SIN_COS: f64 = 0.2;

/// atan z: the Taylor series z − z³/3 + … − z¹³/13 for |z| ≤ [`SERIES_MAX_ATAN`], else the library.
#[inline]
pub fn atan_mf(z: f64) -> f64 {
    if z.abs() <= SERIES_MAX_ATAN {
        let u = z * z;
        z * (1.0
            + u * (-1.0 / 3.0
                + u * (1.0 / 5.0
                    + u * (-1.0 / 7.0 + u * (1.0 / 9.0 + u * (-1.0 / 11.0 + u * (1.0 / 13.0)))))))
    } else {
        z.atan()
    }
}

/// sin x: the Taylor series to x¹¹ for |x| ≤ [`SERIES_MAX_SIN_COS`], else the library.
#[inline]
pub fn sin_mf(x: f64) -> f64 {
    if x.abs() <= SERIES_MAX_SIN_COS {
        let u = x * x;
        x * (1.0
            + u * (-1.0 / 6.0
                + u * (1.0 / 120.0
                    + u * (-1.0 / 5040.0 + u * (1.0 / 362_880.0 + u * (-1.0 / 39_916_800.0))))))
    } else {
        x.sin()
    }
}

/// cos x: the Taylor series to x¹² for |x| ≤ [`SERIES_MAX_SIN_COS`], else the library.
#[inline]
pub fn cos_mf(x: f64) -> f64 {
    if x.abs() <= SERIES_MAX_SIN_COS {
        let u = x * x;
        1.0 + u
            * (-0.5
                + u * (1.0 / 24.0
                    + u * (-1.0 / 720.0
                        + u * (1.0 / 40_320.0
                            + u * (-1.0 / 3_628_800.0 + u * (1.0 / 479_001_600.0))))))
    } else {
        x.cos()
    }
}

/// Largest |x| for which [`asin_mf`] sums its series (first omitted term ≈ 0.0085·x¹⁵,
/// below 10⁻¹⁷ of the result).
pub const SERIES_MAX_ASIN: f64 = 0.1;

/// asin x: the Taylor series to x¹³ for |x| ≤ [`SERIES_MAX_ASIN`], else the library.
#[inline]
pub fn asin_mf(x: f64) -> f64 {
    if x.abs() <= SERIES_MAX_ASIN {
        let u = x * x;
        x * (1.0
            + u * (1.0 / 6.0
                + u * (3.0 / 40.0
                    + u * (15.0 / 336.0
                        + u * (105.0 / 3456.0
                            + u * (945.0 / 42_240.0 + u * (10_395.0 / 599_040.0)))))))
    } else {
        x.asin()
    }
}

/// Largest |x| for which [`tan_mf`] sums its series (first omitted term ≈ 0.0006·x¹⁷,
/// below 10⁻¹⁸ of the result).
pub const SERIES_MAX_TAN: f64 = 0.1;

/// tan x: the Taylor series to x¹⁵ for |x| ≤ [`SERIES_MAX_TAN`], else the library.
#[inline]
pub fn tan_mf(x: f64) -> f64 {
    if x.abs() <= SERIES_MAX_TAN {
        let u = x * x;
        x * (1.0
            + u * (1.0 / 3.0
                + u * (2.0 / 15.0
                    + u * (17.0 / 315.0
                        + u * (62.0 / 2835.0
                            + u * (1382.0 / 155_925.0
                                + u * (21_844.0 / 6_081_075.0
                                    + u * (929_569.0 / 638_512_875.0))))))))
    } else {
        x.tan()
    }
}

/// Beyond this |x|, tanh x rounds to ±1 in f64 (1 − tanh 20 ≈ 8.5·10⁻¹⁸ < half an ulp of 1).
const TANH_SATURATED: f64 = 20.0;

/// tanh x, returning ±1 without a library call where the double result is ±1 anyway
/// (a rolling wheel's spin over its 0.5 rad/s fade rate is ≈ 100).
#[inline]
pub fn tanh_mf(x: f64) -> f64 {
    if x.abs() > TANH_SATURATED {
        1.0_f64.copysign(x)
    } else {
        x.tanh()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest relative difference of the series from the library functions (a few ulp).
    const TOL_SERIES_REL: f64 = 1e-15;

    #[test]
    fn the_small_argument_series_equal_the_library_functions_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        for i in 0..=60_000 {
            let x = -0.3 + 0.6 * i as f64 / 60_000.0;
            for (ours, lib) in [
                (atan_mf(x), x.atan()),
                (sin_mf(x), x.sin()),
                (cos_mf(x), x.cos()),
                (asin_mf(x), x.asin()),
                (tan_mf(x), x.tan()),
            ] {
                if lib != 0.0 {
                    worst = worst.max(((ours - lib) / lib).abs());
                }
            }
        }
        assert!(worst <= TOL_SERIES_REL, "largest relative error {worst:e}");
        assert_eq!(atan_mf(0.0), 0.0);
        for x in [20.0 + 1e-9, 35.0, 1e300, f64::INFINITY] {
            assert_eq!(tanh_mf(x), x.tanh());
            assert_eq!(tanh_mf(-x), (-x).tanh());
        }
        assert!(atan_mf(f64::NAN).is_nan() && sin_mf(f64::NAN).is_nan());
    }
}
