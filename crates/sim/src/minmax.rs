//! The smaller and the larger of two numbers, for the time step's hot loop.
//!
//! `f64::min` and `f64::max` compile natively to a comparison instruction, but in WebAssembly
//! to a call of the compiler's `fmin` / `fmax` (WebAssembly's own `f64.min` treats NaN
//! otherwise), a call per use in the time step. These are the same functions as the comparison
//! the x86 build computes: `y` if it is smaller (larger), or if `x` is NaN; else `x`. So the
//! native results are bit for bit those of `f64::min` / `f64::max`; in WebAssembly they are
//! too, except that of a +0 and a −0 they give `x` (as natively) where `fmin` gives `y`.

/// The smaller of `x` and `y`; `y` if `x` is NaN, `x` if `y` is NaN or they are equal.
#[inline(always)]
pub fn min(x: f64, y: f64) -> f64 {
    if y < x || x.is_nan() { y } else { x }
}

/// The larger of `x` and `y`; `y` if `x` is NaN, `x` if `y` is NaN or they are equal.
#[inline(always)]
pub fn max(x: f64, y: f64) -> f64 {
    if y > x || x.is_nan() { y } else { x }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The same as the standard functions on every pair of a grid of ordinary and special
    /// values (except the order of a +0 and a −0, which the standard leaves open).
    #[test]
    fn agree_with_the_standard_functions() {
        let values = [
            f64::NEG_INFINITY,
            -1e300,
            -2.5,
            -1.0,
            -1e-300,
            -0.0,
            0.0,
            1e-300,
            1e-9,
            1.0,
            2.5,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        for x in values {
            for y in values {
                let zeros = x == 0.0 && y == 0.0;
                let same =
                    |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                if !zeros {
                    assert!(same(min(x, y), x.min(y)), "min({x}, {y})");
                    assert!(same(max(x, y), x.max(y)), "max({x}, {y})");
                } else {
                    assert_eq!(min(x, y).to_bits(), x.to_bits());
                    assert_eq!(max(x, y).to_bits(), x.to_bits());
                }
            }
        }
    }
}
